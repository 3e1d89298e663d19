// The two-slot model store (model_store.h) on the platform's own storage region
// (port::DefaultStorage(): an emulated flash on the host, the RAM flash region on the target):
// saves alternate slots, a save cut off after any write or erase leaves the previous model or
// the new one, a damaged slot falls back to the other. Host and target: CHECK only, statics,
// no heap, no files.
#include <doctest/doctest.h>

#include <cstring>
#include <type_traits>

#include "beckon/engine.h"
#include "beckon/model_image.h"
#include "beckon/model_store.h"
#include "beckon/port/storage.h"
#include "test_support.h"

namespace beckon {
namespace {

// A device in front of another that loses power after a set number of program / erase calls:
// the call that meets the cut programs the first half of its units (an erase is not
// performed), returns -1, and every call after it fails too.
struct PowerCut {
  port::StorageDevice device{};
  port::StorageDevice* inner = nullptr;
  bool armed = false;
  std::uint64_t left = 0;
  bool lost = false;
  std::uint64_t writes = 0;

  void Wrap(port::StorageDevice* d) {
    inner = d;
    device = *d;
    device.context = this;
    device.read = &Read;
    device.program = &Program;
    device.erase = &Erase;
    armed = false;
    lost = false;
    writes = 0;
  }
  void CutAfter(std::uint64_t n) {
    armed = true;
    left = n;
  }
  // True if the call may go ahead; sets *torn for the call the cut interrupts.
  bool Admit(bool* torn) {
    ++writes;
    *torn = false;
    if (lost) return false;
    if (armed && left == 0) {
      lost = true;
      *torn = true;
      return true;
    }
    if (armed) --left;
    return true;
  }
  static PowerCut& Self(const port::StorageDevice& d) { return *static_cast<PowerCut*>(d.context); }
  static int Read(const port::StorageDevice& d, std::uint32_t addr, std::uint8_t* out, std::uint32_t size) {
    PowerCut& s = Self(d);
    if (s.lost) return -1;
    return s.inner->read(*s.inner, addr, out, size);
  }
  static int Program(const port::StorageDevice& d, std::uint32_t addr, const std::uint8_t* data, std::uint32_t size) {
    PowerCut& s = Self(d);
    bool torn = false;
    if (!s.Admit(&torn)) return -1;
    if (!torn) return s.inner->program(*s.inner, addr, data, size);
    const std::uint32_t half = size / 2U / d.program_size * d.program_size;
    if (half > 0U) (void)s.inner->program(*s.inner, addr, data, half);
    return -1;
  }
  static int Erase(const port::StorageDevice& d, std::uint32_t page) {
    PowerCut& s = Self(d);
    bool torn = false;
    if (!s.Admit(&torn)) return -1;
    return torn ? -1 : s.inner->erase(*s.inner, page);
  }
};

port::StorageDevice& Region() {
  port::StorageDevice* d = port::DefaultStorage();
  REQUIRE(d != nullptr);
  return *d;
}

void EraseRegion(port::StorageDevice& d) {
  for (std::uint32_t p = 0; p < d.page_count; ++p) REQUIRE(d.erase(d, p) == 0);
}

// Programs zeros over the program unit holding addr (flash can always clear bits): damage.
// False if the unit was zero already (nothing changed).
bool ClearUnit(port::StorageDevice& d, std::uint32_t addr) {
  std::uint8_t unit[32] = {};
  const std::uint32_t at = addr - addr % d.program_size;
  REQUIRE(d.read(d, at, unit, d.program_size) == 0);
  bool zero = true;
  for (std::uint32_t k = 0; k < d.program_size; ++k) zero = zero && unit[k] == 0U;
  std::uint8_t zeros[32] = {};
  REQUIRE(d.program(d, at, zeros, d.program_size) == 0);
  return !zero;
}

template <std::size_t kCap>
struct StoreFixture {
  using E = Engine<GngModel<kCap>>;
  static constexpr std::size_t kBytes = image::GngImageBytes(kCap);  // saved without a vocabulary (version 6)
  E engine;  // trained step by step: images x, a, b, c
  E loader;
  std::uint8_t x[kBytes];
  std::uint8_t a[kBytes];
  std::uint8_t b[kBytes];
  std::uint8_t c[kBytes];
  std::uint8_t scratch[kBytes];
  std::uint8_t got[kBytes];
  unsigned char snapshot[sizeof(E)];
  std::size_t size = 0;
  PowerCut cut;

  void Prepare() {
    EngineConfig config = test::UnitEngineConfig();
    config.gng.lambda = 10;
    REQUIRE(engine.Init(config, 21) == Status::kOk);
    Rng rng(4);
    Descriptor ex[3];
    for (auto& d : ex) d = test::UniformDescriptor(rng);
    std::uint8_t* images[] = {x, a, b, c};
    for (std::uint8_t* image : images) {
      for (int i = 0; i < 40; ++i) {
        const auto g = static_cast<std::size_t>(i % 3);
        (void)test::TeachOnce(engine, test::ClusteredDescriptor(rng, ex, g), kTableIGoals[g]);
      }
      REQUIRE(SaveModelImage(engine, image, kBytes, &size) == Status::kOk);
    }
    REQUIRE(size == kBytes);
    REQUIRE(std::memcmp(a, b, size) != 0);
    REQUIRE(loader.Init(config, 1) == Status::kOk);
  }

  // Boots a store on the bare region, loads into loader, and names what it found.
  char Reboot(Status* status) {
    ModelStore store;
    REQUIRE(store.Init(&Region()) == Status::kOk);
    *status = store.LoadEngine(loader, scratch, sizeof scratch);
    if (*status != Status::kOk) return '-';
    std::size_t n = 0;
    REQUIRE(SaveModelImage(loader, got, sizeof got, &n) == Status::kOk);
    const std::uint8_t* known[] = {x, a, b, c};
    const char names[] = {'x', 'a', 'b', 'c'};
    for (int i = 0; i < 4; ++i) {
      if (n == size && std::memcmp(got, known[i], n) == 0) return names[i];
    }
    return '?';
  }
};

template <std::size_t kCap>
StoreFixture<kCap>& GetStore() {
  static StoreFixture<kCap> f;
  return f;
}

// The fixture of capacity 4 prepared, and `store` booted on the erased default region.
StoreFixture<4>& PreparedOnErasedRegion(ModelStore* store) {
  auto& f = GetStore<4>();
  f.Prepare();
  EraseRegion(Region());
  REQUIRE(store->Init(&Region()) == Status::kOk);
  return f;
}

TEST_CASE("model store: the default region holds two production images, bad geometry is refused") {
  ModelStore store;
  CHECK(store.slot_capacity() == 0);
  CHECK(store.Init(nullptr) == Status::kInvalidConfig);
  port::StorageDevice odd = Region();
  odd.program_size = 3;
  CHECK(store.Init(&odd) == Status::kInvalidConfig);
  odd = Region();
  odd.page_count = 1;
  CHECK(store.Init(&odd) == Status::kInvalidConfig);
  odd = Region();
  odd.erase = nullptr;
  CHECK(store.Init(&odd) == Status::kInvalidConfig);
  std::uint8_t byte = 1;
  CHECK(store.Save(&byte, 1) == Status::kInvalidConfig);  // not bound
  REQUIRE(store.Init(&Region()) == Status::kOk);
  CHECK(store.slot_capacity() == kDefaultSlotCapacity);
  CHECK(store.slot_capacity() >= ModelImageCapacity<GngModel<kMaxNodes>>());
  CHECK(store.Save(&byte, 0) == Status::kInvalidConfig);
  CHECK(ModelStore::Newer(SlotInfo{true, 0U, 1U, 0U}, SlotInfo{true, 0xFFFFFFFFU, 1U, 0U}));  // wrap-around
  CHECK_FALSE(ModelStore::Newer(SlotInfo{true, 5U, 1U, 0U}, SlotInfo{true, 6U, 1U, 0U}));
  CHECK(ModelStore::Newer(SlotInfo{true, 5U, 1U, 0U}, SlotInfo{false, 9U, 1U, 0U}));
}

TEST_CASE("model store: saves alternate slots, load takes the newest, engines round-trip") {
  ModelStore store;
  auto& f = PreparedOnErasedRegion(&store);
  Status s = Status::kOk;
  CHECK(f.Reboot(&s) == '-');
  CHECK(s == Status::kNoStoredModel);
  std::size_t n = 0;
  CHECK(store.Load(f.got, sizeof f.got, &n) == Status::kNoStoredModel);

  REQUIRE(store.Save(f.a, f.size) == Status::kOk);
  SlotInfo info[2];
  REQUIRE(store.Inspect(0, &info[0]) == Status::kOk);
  REQUIRE(store.Inspect(1, &info[1]) == Status::kOk);
  CHECK(info[0].valid);
  CHECK(info[0].sequence == 1);
  CHECK(info[0].length == f.size);
  CHECK_FALSE(info[1].valid);
  REQUIRE(store.Save(f.b, f.size) == Status::kOk);
  REQUIRE(store.Inspect(1, &info[1]) == Status::kOk);
  CHECK(info[1].valid);
  CHECK(info[1].sequence == 2);
  CHECK(f.Reboot(&s) == 'b');
  REQUIRE(store.Save(f.c, f.size) == Status::kOk);  // replaces a, the older
  REQUIRE(store.Inspect(0, &info[0]) == Status::kOk);
  CHECK(info[0].sequence == 3);
  CHECK(f.Reboot(&s) == 'c');
  REQUIRE(store.Load(f.got, sizeof f.got, &n) == Status::kOk);
  CHECK(n == f.size);
  CHECK(std::memcmp(f.got, f.c, n) == 0);
  CHECK(store.Load(f.got, f.size - 1, &n) == Status::kBufferTooSmall);
  CHECK(store.Save(f.a, store.slot_capacity() + 1) == Status::kCapacityExhausted);

  // SaveEngine / LoadEngine (the engine's state is c, the last image taken).
  REQUIRE(store.Save(f.a, f.size) == Status::kOk);
  REQUIRE(store.SaveEngine(f.engine, f.scratch, sizeof f.scratch) == Status::kOk);
  CHECK(f.Reboot(&s) == 'c');
  CHECK(store.SaveEngine(f.engine, f.scratch, 10) == Status::kBufferTooSmall);
}

TEST_CASE("model store: the newest slot damaged or refused falls back to the other, none leaves the engine as is") {
  ModelStore store;
  auto& f = PreparedOnErasedRegion(&store);
  port::StorageDevice& d = Region();
  const std::uint32_t slot1 = d.page_count / 2U * d.page_size;
  Status s = Status::kOk;
  // Damage at every program unit of the newest slot (header and payload): a is found.
  int wrong = 0;
  int damaged = 0;
  for (std::uint32_t at = 0; at < kSlotHeaderBytes + f.size; at += d.program_size) {
    EraseRegion(d);
    REQUIRE(store.Save(f.a, f.size) == Status::kOk);  // slot 0
    REQUIRE(store.Save(f.b, f.size) == Status::kOk);  // slot 1, newest
    SlotInfo info;
    if (!ClearUnit(d, slot1 + at)) continue;  // zeros already: nothing to damage
    ++damaged;
    REQUIRE(store.Inspect(1, &info) == Status::kOk);
    wrong += info.valid ? 1 : 0;
    wrong += f.Reboot(&s) == 'a' ? 0 : 1;
    // A store over the damaged region saves into the damaged slot, not over a.
    if (at % 128U == 0U) {
      REQUIRE(store.Save(f.c, f.size) == Status::kOk);
      wrong += f.Reboot(&s) == 'c' ? 0 : 1;
    }
  }
  CHECK(wrong == 0);
  CHECK(damaged > static_cast<int>(f.size / 8U));

  // The newest slot holds a valid image the engine refuses (another model kind): the older
  // one is loaded instead.
  static Engine<KnnModel<4>> knn;
  REQUIRE(knn.Init(f.engine.config(), 2) == Status::kOk);
  REQUIRE(knn.Pretrain(Descriptor::Constant(0.5F)) == Status::kOk);
  static std::uint8_t knn_image[ModelImageCapacity<KnnModel<4>>()];
  std::size_t n = 0;
  REQUIRE(SaveModelImage(knn, knn_image, sizeof knn_image, &n) == Status::kOk);
  EraseRegion(d);
  REQUIRE(store.Save(f.a, f.size) == Status::kOk);
  REQUIRE(store.Save(knn_image, n) == Status::kOk);
  CHECK(f.Reboot(&s) == 'a');

  // Both slots damaged: kNoStoredModel and the engine untouched.
  ClearUnit(d, 40);
  ClearUnit(d, slot1 + 40);
  std::memcpy(f.snapshot, &f.loader, sizeof f.loader);
  CHECK(f.Reboot(&s) == '-');
  CHECK(s == Status::kNoStoredModel);
  CHECK(std::memcmp(f.snapshot, &f.loader, sizeof f.loader) == 0);
  // A refused image in the only valid slot: its status, engine untouched.
  REQUIRE(store.Save(knn_image, n) == Status::kOk);
  CHECK(f.Reboot(&s) == '-');
  CHECK(s == Status::kWrongModelKind);
  CHECK(std::memcmp(f.snapshot, &f.loader, sizeof f.loader) == 0);
}

TEST_CASE_TEMPLATE_DEFINE("model store: a save cut off after any write or erase keeps the previous model", T,
                          power_cut) {
  auto& f = GetStore<T::value>();
  f.Prepare();
  port::StorageDevice& d = Region();
  int wrong = 0;
  int completed_at = -1;
  for (int older_full = 0; older_full < 2; ++older_full) {
    for (std::uint64_t k = 0; k < 200 && completed_at < 0; ++k) {
      EraseRegion(d);
      ModelStore plain;
      REQUIRE(plain.Init(&d) == Status::kOk);
      if (older_full == 1) REQUIRE(plain.Save(f.x, f.size) == Status::kOk);  // the slot b will replace
      REQUIRE(plain.Save(f.a, f.size) == Status::kOk);
      f.cut.Wrap(&d);
      f.cut.CutAfter(k);
      ModelStore cut_store;
      REQUIRE(cut_store.Init(&f.cut.device) == Status::kOk);
      const Status saved = cut_store.Save(f.b, f.size);
      Status s = Status::kOk;
      const char found = f.Reboot(&s);
      if (saved == Status::kOk) {
        completed_at = static_cast<int>(k);
        wrong += found == 'b' ? 0 : 1;
      } else {
        CHECK(saved == Status::kStorageError);
        wrong += found == 'a' ? 0 : 1;
      }
      // After the reboot, the next save works and wins.
      ModelStore next;
      REQUIRE(next.Init(&d) == Status::kOk);
      REQUIRE(next.Save(f.c, f.size) == Status::kOk);
      wrong += f.Reboot(&s) == 'c' ? 0 : 1;
    }
    CHECK(completed_at > 2);  // erases, payload programs and the header were all cut once
    completed_at = -1;
  }
  CHECK(wrong == 0);
}
TEST_CASE_TEMPLATE_INVOKE(power_cut, std::integral_constant<std::size_t, 4>, std::integral_constant<std::size_t, 100>);

}  // namespace
}  // namespace beckon
