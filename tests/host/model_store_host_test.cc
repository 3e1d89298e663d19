// Power-safe storage on the host backend: the emulated flash with fault injection
// (port/host/emulated_flash.h) under the two-slot store, and the atomic model file
// (host/model_file.h).
#include <doctest/doctest.h>

#include "temp_dir.h"
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "beckon/engine.h"
#include "beckon/model_image.h"
#include "beckon/model_store.h"
#include "beckon/port/host/emulated_flash.h"
#include "beckon/port/host/log.h"
#include "formats/model_file.h"
#include "beckon/teacher.h"

namespace fs = std::filesystem;
using beckon::port::host::EmulatedFlash;
using beckon::host::FileModelStore;
using beckon::host::ModelFileError;

namespace beckon {
namespace {

EngineConfig StoreConfig() {
  EngineConfig c;
  c.gng.lambda = 10;
  return c;
}

Descriptor Sample(Rng& rng, std::size_t g) {
  Descriptor d;
  for (Eigen::Index k = 0; k < d.size(); ++k) {
    d[k] = 0.2F + 0.3F * static_cast<float>(g) + 0.05F * rng.Uniform01() + 0.01F * static_cast<float>(k % 4);
  }
  return d;
}

// Three images of one engine as it learns (a, b, c), plus a loader engine.
template <class Model>
struct Images {
  std::unique_ptr<Engine<Model>> engine = std::make_unique<Engine<Model>>();
  std::unique_ptr<Engine<Model>> loader = std::make_unique<Engine<Model>>();
  std::vector<std::vector<std::uint8_t>> image;

  Images() {
    REQUIRE(engine->Init(StoreConfig(), 9) == Status::kOk);
    REQUIRE(loader->Init(StoreConfig(), 1) == Status::kOk);
    Rng rng(2);
    for (int step = 0; step < 3; ++step) {
      for (int i = 0; i < 60; ++i) {
        const auto g = static_cast<std::size_t>(i % 3);
        if (i % 4 == 0) (void)engine->Pretrain(Sample(rng, g));
        Decision d;
        if (engine->DecideOn(Sample(rng, g), &d) != Status::kOk) continue;
        const Reward r = GoalReward(d, kTableIGoals[g], 0.1F);
        REQUIRE(engine->Reward(r) == Status::kOk);
      }
      std::vector<std::uint8_t> bytes(ModelImageCapacity<Model>());
      std::size_t n = 0;
      REQUIRE(SaveModelImage(*engine, bytes.data(), bytes.size(), &n) == Status::kOk);
      bytes.resize(n);
      image.push_back(bytes);
    }
    REQUIRE(image[0] != image[1]);
    REQUIRE(image[1] != image[2]);
  }

  // Which image a fresh boot over the device loads: 'a', 'b', 'c', '-' (none) or '?'.
  char Boot(port::StorageDevice& device, Status* status = nullptr) {
    ModelStore store;
    REQUIRE(store.Init(&device) == Status::kOk);
    std::vector<std::uint8_t> buffer(ModelImageCapacity<Model>());
    const Status s = store.LoadEngine(*loader, buffer.data(), buffer.size());
    if (status != nullptr) *status = s;
    if (s != Status::kOk) return '-';
    std::vector<std::uint8_t> got(ModelImageCapacity<Model>());
    std::size_t n = 0;
    REQUIRE(SaveModelImage(*loader, got.data(), got.size(), &n) == Status::kOk);
    got.resize(n);
    for (std::size_t i = 0; i < image.size(); ++i) {
      if (got == image[i]) return static_cast<char>('a' + i);
    }
    return '?';
  }
};

Status SaveTo(port::StorageDevice& device, const std::vector<std::uint8_t>& image) {
  ModelStore store;
  REQUIRE(store.Init(&device) == Status::kOk);
  return store.Save(image.data(), image.size());
}

TEST_CASE("emulated flash: erase sets 0xFF, program only clears bits, misuse is refused") {
  EmulatedFlash flash(64, 4, 4);
  port::StorageDevice& d = flash.device();
  CHECK(d.size_bytes() == 256);
  std::uint8_t data[8] = {0x0F, 0xF0, 0x00, 0xFF, 1, 2, 3, 4};
  REQUIRE(d.program(d, 8, data, 8) == 0);
  CHECK(flash.bytes()[8] == 0x0F);
  CHECK(flash.bytes()[11] == 0xFF);
  const std::uint8_t more[4] = {0xF0, 0x0F, 0xFF, 0xFF};
  REQUIRE(d.program(d, 8, more, 4) == 0);  // AND: raising bits does nothing
  CHECK(flash.bytes()[8] == 0x00);
  CHECK(flash.bytes()[9] == 0x00);
  CHECK(flash.overwrites() == 3);  // bytes that asked to raise a bit
  CHECK(d.program(d, 2, data, 4) == -2);   // misaligned
  CHECK(d.program(d, 60, data, 8) == -2);  // crosses a page
  CHECK(d.program(d, 252, data, 8) == -2); // beyond the end
  CHECK(d.erase(d, 4) == -2);
  std::uint8_t out[4];
  CHECK(d.read(d, 254, out, 4) == -2);
  CHECK(flash.misuses() == 5);
  REQUIRE(d.erase(d, 0) == 0);
  CHECK(flash.bytes()[8] == 0xFF);

  // Two more operations complete, the third is torn, then the power is gone.
  flash.CutPowerAfter(2);
  REQUIRE(d.erase(d, 1) == 0);
  REQUIRE(d.program(d, 0, data, 8) == 0);
  CHECK(d.program(d, 64, data, 8) == -1);  // torn: the first half written
  CHECK(flash.bytes()[64] == 0x0F);
  CHECK(flash.bytes()[68] == 0xFF);
  CHECK(flash.power_lost());
  CHECK(d.read(d, 0, out, 4) == -1);
  CHECK(d.erase(d, 2) == -1);
  flash.RestorePower();
  REQUIRE(d.read(d, 0, out, 4) == 0);
  CHECK(out[0] == 0x0F);
  // A torn erase leaves the second half of the page as it was.
  flash.CutPowerAfter(0);
  CHECK(d.erase(d, 0) == -1);
  CHECK(flash.bytes()[0] == 0xFF);
  CHECK(flash.bytes()[32] == 0xFF);
  flash.RestorePower();
  flash.FlipBit(3, 7);
  CHECK(flash.bytes()[3] == 0x7F);
}

template <class Model>
void CutEverywhere(std::uint32_t page, std::uint32_t pages, std::uint32_t unit) {
  Images<Model> im;
  INFO("page ", page, ", program unit ", unit, ", image ", im.image[1].size(), " bytes");
  EmulatedFlash flash(page, pages, unit);
  int wrong = 0;
  std::uint64_t steps = 0;
  for (int older_holds_c = 0; older_holds_c < 2; ++older_holds_c) {
    for (std::uint64_t k = 0;; ++k) {
      REQUIRE(k < 10000);
      flash.RestorePower();
      flash.EraseAll();
      if (older_holds_c == 1) REQUIRE(SaveTo(flash.device(), im.image[2]) == Status::kOk);
      REQUIRE(SaveTo(flash.device(), im.image[0]) == Status::kOk);
      const std::uint64_t before = flash.writes();
      flash.CutPowerAfter(k);
      const Status saved = SaveTo(flash.device(), im.image[1]);
      flash.RestorePower();
      const char found = im.Boot(flash.device());
      if (saved == Status::kOk) {
        wrong += found == 'b' ? 0 : 1;
        steps = flash.writes() - before;
        break;
      }
      CHECK(saved == Status::kStorageError);
      wrong += found == 'a' ? 0 : 1;
      // The next save after the reboot works.
      REQUIRE(SaveTo(flash.device(), im.image[2]) == Status::kOk);
      wrong += im.Boot(flash.device()) == 'c' ? 0 : 1;
    }
  }
  CHECK(wrong == 0);
  CHECK(steps > 2);
  CHECK(flash.overwrites() == 0);  // the store never programs without erasing
  CHECK(flash.misuses() == 0);
  MESSAGE("save of ", im.image[1].size(), " bytes = ", steps, " erase/program steps, each cut once");
}

TEST_CASE("model store on emulated flash: a save cut off at every erase and program keeps the previous model") {
  CutEverywhere<GngModel<4>>(64, 40, 1);
  CutEverywhere<GngModel<4>>(256, 8, 16);
  CutEverywhere<GngModel<100>>(256, 140, 4);
  CutEverywhere<GngModel<100>>(4096, 10, 32);
  CutEverywhere<KnnModel<kKnnCapacity>>(4096, 32, 4);
}

template <class Model>
void DamageEverywhere(std::size_t stride) {
  Images<Model> im;
  EmulatedFlash flash(256, 2 * static_cast<std::uint32_t>((im.image[1].size() + kSlotHeaderBytes + 255) / 256), 4);
  const std::size_t slot1 = flash.bytes().size() / 2;
  const std::size_t end = kSlotHeaderBytes + im.image[1].size();
  REQUIRE(SaveTo(flash.device(), im.image[0]) == Status::kOk);  // slot 0
  REQUIRE(SaveTo(flash.device(), im.image[1]) == Status::kOk);  // slot 1
  const std::vector<std::uint8_t> good = flash.bytes();
  int wrong = 0;
  int tried = 0;
  for (std::size_t at = 0; at < end; ++at) {
    if (at >= 64 && at % stride != 0 && at + 4 < end) continue;
    ++tried;
    // A bit flipped in the newest slot: the older image is loaded.
    flash.bytes() = good;
    flash.FlipBit(static_cast<std::uint32_t>(slot1 + at), static_cast<unsigned>(at % 8));
    wrong += im.Boot(flash.device()) == 'a' ? 0 : 1;
    // The newest slot cut off at this byte (erased from here on): the older image.
    flash.bytes() = good;
    std::fill(flash.bytes().begin() + static_cast<std::ptrdiff_t>(slot1 + at),
              flash.bytes().begin() + static_cast<std::ptrdiff_t>(slot1 + end), std::uint8_t{0xFF});
    wrong += im.Boot(flash.device()) == 'a' ? 0 : 1;
    // A flip in the older slot does not matter.
    flash.bytes() = good;
    flash.FlipBit(static_cast<std::uint32_t>(at), 3);
    wrong += im.Boot(flash.device()) == 'b' ? 0 : 1;
  }
  CHECK(tried > 60);
  CHECK(wrong == 0);
  // Both slots damaged: nothing is loaded and the loader is untouched.
  flash.bytes() = good;
  flash.FlipBit(100, 1);
  flash.FlipBit(static_cast<std::uint32_t>(slot1 + 100), 1);
  std::vector<unsigned char> before(sizeof(Engine<Model>));
  std::memcpy(before.data(), im.loader.get(), before.size());
  Status s = Status::kOk;
  CHECK(im.Boot(flash.device(), &s) == '-');
  CHECK(s == Status::kNoStoredModel);
  CHECK(std::memcmp(before.data(), im.loader.get(), before.size()) == 0);
}

TEST_CASE("model store on emulated flash: a bit flip or a cut at every byte of the newest slot falls back" *
          doctest::test_suite("slow")) {
  DamageEverywhere<GngModel<4>>(1);
  DamageEverywhere<KnnModel<16>>(1);
  DamageEverywhere<GngModel<100>>(11);
}

TEST_CASE("model store: a storage failure is reported through the port's Log, naming the step") {
  namespace ph = beckon::port::host;
  EmulatedFlash flash(256, 4, 4);
  ModelStore store;
  REQUIRE(store.Init(&flash.device()) == Status::kOk);
  std::vector<std::uint8_t> image(300);
  for (std::size_t k = 0; k < image.size(); ++k) image[k] = static_cast<std::uint8_t>(k * 7U + 1U);
  const auto pages = static_cast<std::uint64_t>((300U + kSlotHeaderBytes + 255U) / 256U);  // 2: the erases of one save

  ph::ClearLog();
  flash.CutPowerAfter(0);  // the first erase fails
  CHECK(store.Save(image.data(), image.size()) == Status::kStorageError);
  CHECK(ph::LoggedMessages() == std::vector<std::string>{"store: erase failed"});

  flash.RestorePower();
  ph::ClearLog();
  flash.CutPowerAfter(pages);  // both erases work, the first program fails
  CHECK(store.Save(image.data(), image.size()) == Status::kStorageError);
  CHECK(ph::LoggedMessages() == std::vector<std::string>{"store: program failed"});

  flash.RestorePower();
  ph::ClearLog();
  REQUIRE(store.Save(image.data(), image.size()) == Status::kOk);
  CHECK(ph::LoggedMessages().empty());  // a good save logs nothing
  flash.CutPowerAfter(0);
  REQUIRE(store.Save(image.data(), image.size()) == Status::kStorageError);  // loses power: reads fail too
  ph::ClearLog();
  std::vector<std::uint8_t> back(image.size());
  std::size_t size = 0;
  CHECK(store.Load(back.data(), back.size(), &size) == Status::kStorageError);
  CHECK(ph::LoggedMessages() == std::vector<std::string>{"store: read failed"});
  flash.RestorePower();
}

TEST_CASE("model store: the host's DefaultStorage is an emulated flash of the documented geometry") {
  port::StorageDevice* d = port::DefaultStorage();
  REQUIRE(d != nullptr);
  CHECK(d == port::DefaultStorage());
  CHECK(d->page_size == port::kDefaultStoragePageBytes);
  CHECK(d->page_count == port::kDefaultStoragePages);
  CHECK(d->program_size == 4);
}

// --- the model file --------------------------------------------------------------------------

using beckon::test::TempDir;

void WriteBytes(const std::string& path, const std::vector<std::uint8_t>& bytes, std::size_t n) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(n));
}

TEST_CASE("model file: atomic save and load, a crash before the rename keeps the old model") {
  const TempDir dir;
  Images<GngModel<4>> im;
  const FileModelStore file(dir.Path("model.bkm"));
  CHECK_FALSE(file.Exists());
  CHECK_FALSE(file.Load(*im.loader));  // no file: false, engine as it was
  file.Save(*im.engine);
  CHECK(file.Exists());
  CHECK_FALSE(fs::exists(dir.Path("model.bkm.tmp")));
  CHECK(fs::file_size(dir.Path("model.bkm")) == im.image[2].size());
  CHECK(file.Load(*im.loader));
  std::vector<std::uint8_t> got(ModelImageCapacity<GngModel<4>>());
  std::size_t n = 0;
  REQUIRE(SaveModelImage(*im.loader, got.data(), got.size(), &n) == Status::kOk);
  got.resize(n);
  CHECK(got == im.image[2]);

  // A save that died after writing part of the temporary: the file is untouched and loads;
  // the next save replaces the stale temporary.
  WriteBytes(dir.Path("model.bkm.tmp"), im.image[0], 100);
  CHECK(file.Load(*im.loader));
  file.Save(*im.engine);
  CHECK_FALSE(fs::exists(dir.Path("model.bkm.tmp")));
}

TEST_CASE("model file: truncated, flipped, foreign or mismatched files are refused with a reason") {
  const TempDir dir;
  Images<GngModel<4>> im;
  const std::string path = dir.Path("m.bkm");
  const FileModelStore file(path);
  const std::vector<std::uint8_t>& image = im.image[1];
  std::vector<unsigned char> before(sizeof(Engine<GngModel<4>>));
  std::memcpy(before.data(), im.loader.get(), before.size());
  int accepted = 0;
  for (std::size_t n = 0; n < image.size(); ++n) {
    WriteBytes(path, image, n);
    try {
      (void)file.Load(*im.loader);
      ++accepted;
    } catch (const ModelFileError& e) {
      CHECK((e.status() == Status::kTruncatedImage || e.status() == Status::kBadMagic));
    }
  }
  for (std::size_t at = 0; at < image.size(); ++at) {
    std::vector<std::uint8_t> bad = image;
    bad[at] = static_cast<std::uint8_t>(bad[at] ^ (1U << (at % 8U)));
    WriteBytes(path, bad, bad.size());
    try {
      (void)file.Load(*im.loader);
      ++accepted;
    } catch (const ModelFileError&) {
    }
  }
  CHECK(accepted == 0);
  CHECK(std::memcmp(before.data(), im.loader.get(), before.size()) == 0);

  WriteBytes(path, image, image.size());
  EngineConfig other = StoreConfig();
  other.learner.radius = Radius::kSmall;
  auto engine = std::make_unique<Engine<GngModel<4>>>();
  REQUIRE(engine->Init(other, 1) == Status::kOk);
  try {
    (void)file.Load(*engine);
    FAIL("a model learned with another radius was accepted");
  } catch (const ModelFileError& e) {
    CHECK(e.status() == Status::kConfigMismatch);
    CHECK(std::string(e.what()).find(path + ": not a usable model image: config-mismatch (the model was learned with") == 0);
  }
  auto big = std::make_unique<Engine<GngModel<100>>>();
  REQUIRE(big->Init(StoreConfig(), 1) == Status::kOk);
  CHECK_THROWS_WITH_AS((void)FileModelStore(path).Load(*big), doctest::Contains("capacity-mismatch"), ModelFileError);

  std::ofstream(dir.Path("text.bkm")) << "timestamp_us,HEAD.x,HEAD.y,HEAD.z\n";
  CHECK_THROWS_WITH_AS((void)FileModelStore(dir.Path("text.bkm")).Load(*im.loader), doctest::Contains("bad-magic"),
                       ModelFileError);
  // Too large to be an image of this engine, a folder, an unwritable place.
  WriteBytes(path, std::vector<std::uint8_t>(10000, 0x42), 10000);
  CHECK_THROWS_WITH_AS((void)file.Load(*im.loader), doctest::Contains("bad-magic"), ModelFileError);
  fs::resize_file(path, host::kMaxModelFileBytes + 1);  // sparse: refused before reading
  CHECK_THROWS_WITH_AS((void)file.Load(*im.loader), doctest::Contains("too large for a model image"), std::runtime_error);
  CHECK_THROWS_WITH_AS((void)FileModelStore(dir.path().string()).Load(*im.loader), doctest::Contains("not a regular file"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(FileModelStore(dir.Path("missing/m.bkm")).Save(*im.engine), doctest::Contains("cannot create"),
                       std::runtime_error);
  if (::geteuid() != 0) {
    fs::permissions(dir.path(), fs::perms::owner_read | fs::perms::owner_exec);
    CHECK_THROWS_WITH_AS(FileModelStore(dir.Path("m2.bkm")).Save(*im.engine), doctest::Contains("Permission denied"),
                         std::runtime_error);
    fs::permissions(dir.path(), fs::perms::owner_all);
  }
}


std::vector<std::uint8_t> FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST_CASE("model file: FIFOs, devices, links and write-protected files (docs/model-image.md)") {
  const TempDir dir;
  Images<GngModel<4>> im;
  SUBCASE("a FIFO is refused at once, not waited on") {
    const std::string fifo = dir.Path("fifo.bkm");
    REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
    CHECK_THROWS_WITH_AS((void)FileModelStore(fifo).Load(*im.loader), doctest::Contains("is a FIFO"), std::runtime_error);
    CHECK_THROWS_WITH_AS(FileModelStore(fifo).Save(*im.engine), doctest::Contains("is a FIFO"), std::runtime_error);
    CHECK_THROWS_WITH_AS(beckon::host::CheckWritable(fifo), doctest::Contains("is a FIFO"), std::runtime_error);
  }
  SUBCASE("a device is refused before a byte is read") {
    CHECK_THROWS_WITH_AS((void)FileModelStore("/dev/zero").Load(*im.loader), doctest::Contains("is a device"),
                         std::runtime_error);
  }
  SUBCASE("a symbolic link is refused, never written through, and a dangling one creates nothing (issue 24)") {
    // As another user would plant it in a shared folder: the link points at a file of ours.
    const std::string victim = dir.Path("notes.txt");
    std::ofstream(victim) << "my notes\n";
    const std::string link = dir.Path("link.bkm");
    fs::create_symlink(victim, link);
    const std::string refusal = "link.bkm: is a symbolic link to " + victim;
    CHECK_THROWS_WITH_AS(FileModelStore(link).Save(*im.engine), doctest::Contains(refusal.c_str()), std::runtime_error);
    CHECK_THROWS_WITH_AS(beckon::host::CheckWritable(link), doctest::Contains("never saves through a link"),
                         std::runtime_error);
    CHECK(fs::is_symlink(link));
    const std::vector<std::uint8_t> notes = FileBytes(victim);
    CHECK(std::string(notes.begin(), notes.end()) == "my notes\n");
    CHECK_FALSE(fs::exists(link + ".tmp"));
    CHECK_FALSE(fs::exists(victim + ".tmp"));
    const std::string dangling = dir.Path("dangling.bkm");
    fs::create_symlink("models/new.bkm", dangling);
    CHECK_THROWS_WITH_AS(FileModelStore(dangling).Save(*im.engine), doctest::Contains("is a symbolic link"),
                         std::runtime_error);
    CHECK_THROWS_AS(beckon::host::CheckWritable(dangling), std::runtime_error);
    CHECK_FALSE(fs::exists(dir.Path("models/new.bkm")));
    CHECK_FALSE(fs::exists(dir.Path("models")));
  }
  SUBCASE("a write-protected file is not replaced; an existing file keeps its mode") {
    const std::string ro = dir.Path("ro.bkm");
    WriteBytes(ro, im.image[0], im.image[0].size());
    fs::permissions(ro, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    CHECK_THROWS_WITH_AS(FileModelStore(ro).Save(*im.engine), doctest::Contains("write-protected (mode 444)"),
                         std::runtime_error);
    CHECK_THROWS_WITH_AS(beckon::host::CheckWritable(ro), doctest::Contains("write-protected"), std::runtime_error);
    CHECK(FileBytes(ro) == im.image[0]);
    CHECK((fs::status(ro).permissions() & fs::perms::all) == (fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read));
    const std::string priv = dir.Path("private.bkm");
    WriteBytes(priv, im.image[0], im.image[0].size());
    fs::permissions(priv, fs::perms::owner_read | fs::perms::owner_write);
    FileModelStore(priv).Save(*im.engine);
    CHECK((fs::status(priv).permissions() & fs::perms::all) == (fs::perms::owner_read | fs::perms::owner_write));
    CHECK(FileBytes(priv) == im.image[2]);
  }
  SUBCASE("a save that fails half-way (file size limit, as on a full disk) leaves no temporary and the old file") {
    const std::string path = dir.Path("full.bkm");
    WriteBytes(path, im.image[0], im.image[0].size());
    rlimit old{};
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &old) == 0);
    void (*old_handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = old;
    small.rlim_cur = 64;  // the write of the image fails with EFBIG after 64 bytes
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
    bool threw = false;
    try {
      FileModelStore(path).Save(*im.engine);
    } catch (const std::runtime_error& e) {
      threw = true;
      CHECK(std::string(e.what()).find("cannot write") != std::string::npos);
    }
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &old) == 0);
    std::signal(SIGXFSZ, old_handler);
    CHECK(threw);
    CHECK_FALSE(fs::exists(path + ".tmp"));
    CHECK(FileBytes(path) == im.image[0]);
  }
  SUBCASE("CheckWritable names a missing folder before any work") {
    CHECK_THROWS_WITH_AS(beckon::host::CheckWritable(dir.Path("nodir/x.bkm")), doctest::Contains("nodir"),
                         std::runtime_error);
    CHECK_NOTHROW(beckon::host::CheckWritable(dir.Path("fresh.bkm")));
  }
}

}  // namespace
}  // namespace beckon
