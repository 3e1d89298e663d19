# beckon::core — the allocation-free engine. No heap, exceptions, RTTI or I/O.
# It sees Eigen and port/include only; nothing from host/ or a port backend.
# The core's sources: the engine and, in src/learner/, the paper's learner and each unit beyond
# it (learner/units.h); a unit compiled out (BECKON_WITH_<FEATURE> 0) compiles to nothing.
set(BECKON_CORE_SOURCES
  src/descriptor.cc
  src/statistics.cc
  src/gng.cc
  src/actions.cc
  src/learner/paper.cc
  src/learner/steps.cc
  src/learner/alternate.cc
  src/learner/region.cc
  src/learner/walk.cc
  src/learner/spread.cc
  src/learner/share.cc
  src/models.cc
  src/teacher.cc
  src/engine.cc
  src/math.cc
  src/model_image.cc
  src/model_store.cc
  src/spotter.cc
  src/status.cc
)
set(BECKON_CORE_SOURCES ${BECKON_CORE_SOURCES} CACHE INTERNAL "the core's sources, for beckon_core_variant()")
add_library(beckon_core STATIC ${BECKON_CORE_SOURCES})
add_library(beckon::core ALIAS beckon_core)

# x86-64: the node-parallel nearest-node kernels (core/src/gng_lanes.h), one unit per vector
# width; gng.cc picks the widest the CPU runs, so the build still runs on any x86-64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(beckon_core PRIVATE src/gng_lanes_avx512.cc src/gng_lanes_avx2.cc src/gng_lanes_sse2.cc)
  set_source_files_properties(src/gng_lanes_avx512.cc PROPERTIES COMPILE_OPTIONS "-mavx512f")
  set_source_files_properties(src/gng_lanes_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2")
endif()

# The features beyond the paper (config.h, features.h), littlefs-style compile switches: each
# BECKON_WITH_<FEATURE> option (default ON: the host and the test images build all of them and
# choose at run time) travels with beckon::core as a compile definition. A firmware project that
# includes beckon with add_subdirectory() sets the ones it does not use OFF; with all OFF the
# engine is the paper's. A config or model image needing a feature left out is refused
# (Status::kUnsupportedFeature). beckon_core_variant() below builds further libraries with
# their own feature sets in the same build (tools/size: the "paper" and "teach" images).
set(BECKON_FEATURES STATISTICS MONOTONE STEPS ALTERNATE REGION SHOWN WALK ADOPT TAUGHT NEAREST PERONA_MALIK FOLLOW SHARE GROWTH
  CACHE INTERNAL "the features beyond the paper, each a BECKON_WITH_<FEATURE> switch")
set(BECKON_FEATURE_HELP_STATISTICS "the statistics descriptor (--descriptor statistics)")
set(BECKON_FEATURE_HELP_MONOTONE "the monotone rule (--rule monotone)")
set(BECKON_FEATURE_HELP_STEPS "step adaptation (--step-growth, --step-shrink)")
set(BECKON_FEATURE_HELP_ALTERNATE "the alternating heading search (--search alternate)")
set(BECKON_FEATURE_HELP_REGION "the region search (--search region)")
set(BECKON_FEATURE_HELP_SHOWN "the region search's refused-end base (region search with a spread)")
set(BECKON_FEATURE_HELP_WALK "the walk a cluster follows (any --spread)")
set(BECKON_FEATURE_HELP_ADOPT "spread from the GNG cluster (--spread neighbours, component)")
set(BECKON_FEATURE_HELP_TAUGHT "spread of what was taught (--spread taught)")
set(BECKON_FEATURE_HELP_NEAREST "--spread nearest (needs STATISTICS and TAUGHT)")
set(BECKON_FEATURE_HELP_PERONA_MALIK "the Perona-Malik evolution of the paper's descriptor (--evolution pm)")
set(BECKON_FEATURE_HELP_SHARE "--spread shared (needs NEAREST)")
set(BECKON_FEATURE_HELP_GROWTH "a GNG that grows while a person teaches (--growth protect, grow; a teaching setting, in no model image)")
set(BECKON_FEATURE_HELP_FOLLOW "the person spotter (SpotMode::kFollow, spot --spotter follow; a spotter setting, in no model image)")
foreach(feature IN LISTS BECKON_FEATURES)
  option(BECKON_WITH_${feature} "compile in ${BECKON_FEATURE_HELP_${feature}}" ON)
endforeach()

# The settings every core library shares (beckon_core and its variants).
function(beckon_core_settings target)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(${target}
    PUBLIC Eigen3::Eigen beckon_port_interface
    PRIVATE beckon_warnings beckon_sanitizers)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_definitions(${target} PUBLIC
    BECKON_MAX_NODES=${BECKON_MAX_NODES} BECKON_KNN_CAPACITY=${BECKON_KNN_CAPACITY}
    BECKON_MAX_GESTURES=${BECKON_MAX_GESTURES})
  if(BECKON_DCHECK)
    target_compile_definitions(${target} PUBLIC BECKON_ENABLE_DCHECK=1)
  endif()
  target_compile_definitions(${target}
    PUBLIC EIGEN_DONT_VECTORIZE EIGEN_MAX_STATIC_ALIGN_BYTES=0 EIGEN_UNROLLING_LIMIT=0
    PRIVATE EIGEN_NO_MALLOC EIGEN_NO_IO)
  target_compile_options(${target}
    PUBLIC -ffp-contract=off -fno-math-errno
    PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
  # Eigen's headers, parsed once per library instead of once per source: on the Arm toolchain
  # they are about three quarters of each core source's compile time (the code itself is
  # generated at link time, LTO).
  if(BECKON_BARE_METAL)
    target_precompile_headers(${target} PRIVATE <Eigen/Core>)
  endif()
endfunction()

# beckon_core_variant(<target> [FEATURES <feature>...]): a core library with exactly these
# features (names as in BECKON_FEATURES; the rest 0). Its types differ from beckon_core's
# (the per-entry state is in the types), so an executable links one core library only.
function(beckon_core_variant target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "FEATURES")
  foreach(feature IN LISTS arg_FEATURES)
    if(NOT feature IN_LIST BECKON_FEATURES)
      message(FATAL_ERROR "beckon_core_variant(${target}): unknown feature ${feature} (one of ${BECKON_FEATURES})")
    endif()
  endforeach()
  list(TRANSFORM BECKON_CORE_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/core/ OUTPUT_VARIABLE sources)
  add_library(${target} STATIC ${sources})
  beckon_core_settings(${target})
  if(NOT BECKON_BARE_METAL)  # one node at a time: the x86-64 lane kernels are beckon_core's
    target_compile_definitions(${target} PUBLIC BECKON_SCALAR_DISTANCE)
  endif()
  foreach(feature IN LISTS BECKON_FEATURES)
    if(feature IN_LIST arg_FEATURES)
      target_compile_definitions(${target} PUBLIC BECKON_WITH_${feature}=1)
    else()
      target_compile_definitions(${target} PUBLIC BECKON_WITH_${feature}=0)
    endif()
  endforeach()
endfunction()

set(BECKON_MAX_NODES 100 CACHE STRING "GNG pool size of the production engine (2..1000)")
set(BECKON_KNN_CAPACITY 512 CACHE STRING "kNN memory entries of the production engine (1..65535)")
set(BECKON_MAX_GESTURES 8 CACHE STRING "gestures a vocabulary holds (3..255; teacher.h)")
beckon_core_settings(beckon_core)
foreach(feature IN LISTS BECKON_FEATURES)
  if(BECKON_WITH_${feature})
    target_compile_definitions(beckon_core PUBLIC BECKON_WITH_${feature}=1)
  else()
    target_compile_definitions(beckon_core PUBLIC BECKON_WITH_${feature}=0)
  endif()
endforeach()

