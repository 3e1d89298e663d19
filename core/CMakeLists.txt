# beckon::core — the allocation-free engine. No heap, exceptions, RTTI or I/O.
# It sees Eigen and port/include only; nothing from host/ or a port backend.
add_library(beckon_core STATIC
  src/descriptor.cc
  src/statistics.cc
  src/gng.cc
  src/actions.cc
  src/models.cc
  src/teacher.cc
  src/engine.cc
  src/math.cc
  src/model_image.cc
  src/model_store.cc
  src/spotter.cc
  src/status.cc
)
add_library(beckon::core ALIAS beckon_core)

# x86-64: the node-parallel nearest-node kernels (core/src/gng_lanes.h), one unit per vector
# width; gng.cc picks the widest the CPU runs, so the build still runs on any x86-64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(beckon_core PRIVATE src/gng_lanes_avx512.cc src/gng_lanes_avx2.cc src/gng_lanes_sse2.cc)
  set_source_files_properties(src/gng_lanes_avx512.cc PROPERTIES COMPILE_OPTIONS "-mavx512f")
  set_source_files_properties(src/gng_lanes_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2")
endif()

target_include_directories(beckon_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(beckon_core
  PUBLIC Eigen3::Eigen beckon_port_interface
  PRIVATE beckon_warnings beckon_sanitizers)
target_compile_features(beckon_core PUBLIC cxx_std_17)

# The capacities are part of every type's layout: they travel with the target, so a library
# and the application that links it can never disagree (config.h checks the values).
set(BECKON_MAX_NODES 100 CACHE STRING "GNG pool size of the production engine (2..1000)")
set(BECKON_KNN_CAPACITY 512 CACHE STRING "kNN memory entries of the production engine (1..65535)")
# The statistics descriptor (DescriptorKind::kStatistics): its window (2.7 KB) and code are
# compiled in on the host; the Cortex-M images keep the paper's descriptor until the learner
# units make room in their budgets (an engine without it refuses a statistics config).
if(BECKON_BARE_METAL)
  set(BECKON_STATISTICS_DEFAULT OFF)
else()
  set(BECKON_STATISTICS_DEFAULT ON)
endif()
option(BECKON_WITH_STATISTICS "compile the statistics descriptor into the engine" ${BECKON_STATISTICS_DEFAULT})
if(BECKON_WITH_STATISTICS)
  set(BECKON_WITH_STATISTICS_VALUE 1)
else()
  set(BECKON_WITH_STATISTICS_VALUE 0)
endif()
# The person spotter (SpotMode::kFollow, issue 22): compiled in with the statistics descriptor
# by default (the two make the teaching image; the paper's image has no room for its 1.4 KB of
# flash). Without it a kFollow config is refused (kInvalidConfig).
option(BECKON_WITH_FOLLOW "compile the person spotter (SpotMode::kFollow) into the core" ${BECKON_WITH_STATISTICS})
if(BECKON_WITH_FOLLOW)
  set(BECKON_WITH_FOLLOW_VALUE 1)
else()
  set(BECKON_WITH_FOLLOW_VALUE 0)
endif()
target_compile_definitions(beckon_core PUBLIC
  BECKON_MAX_NODES=${BECKON_MAX_NODES} BECKON_KNN_CAPACITY=${BECKON_KNN_CAPACITY}
  BECKON_WITH_STATISTICS=${BECKON_WITH_STATISTICS_VALUE} BECKON_WITH_FOLLOW=${BECKON_WITH_FOLLOW_VALUE})
# Precondition checks (port.h BECKON_DCHECK): off in every shipped build, on in host-dcheck.
if(BECKON_DCHECK)
  target_compile_definitions(beckon_core PUBLIC BECKON_ENABLE_DCHECK=1)
endif()

# These settings are part of the core's ABI and numerics, so they travel with the target:
# - no SIMD alignment or vectorisation: the M4 has none, and host and target must sum floats
#   in the same order;
# - no unrolling of the 20-element reductions (code size on the target, same order on both);
# - no fused multiply-add contraction: arm-none-eabi-gcc contracts by default, x86-64 does not.
target_compile_definitions(beckon_core
  PUBLIC EIGEN_DONT_VECTORIZE EIGEN_MAX_STATIC_ALIGN_BYTES=0 EIGEN_UNROLLING_LIMIT=0
  # Any heap request from Eigen inside the core asserts (fixed sizes never ask). Host code
  # may use dynamic Eigen types, so this stays private to the core's own sources.
  # No stream operators in the core either (docs/porting.md §2 says what this cannot remove).
  PRIVATE EIGEN_NO_MALLOC EIGEN_NO_IO)
target_compile_options(beckon_core
  PUBLIC -ffp-contract=off -fno-math-errno
  PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
