# Size-check images (Pigweed size_report style): base.elf is the board runtime with an empty
# main; each engine image adds one production engine fed with volatile input, built against a
# core library with exactly the features it names (beckon_core_variant, core/CMakeLists.txt):
#   size_paper   the paper's learner, the GNG and the paper's descriptor (no feature at all)
#   size_teach   teach's default learner (FewRewardsLearner: monotone, taught, walk, region,
#                shown), the statistics descriptor beside the paper's, and the spotter
# and the same again with model save / load through the two-slot store (*_store: engine +
# model image + store). tools/size_report reads them (arm-none-eabi-size -A), the .su / .ci
# files of their core and of with_engine.cc, and prints flash, static RAM and worst-case stack
# of the engine calls against tools/size/budgets.h. All link with the heap guard (beckon::port).
add_executable(size_base base.cc)
beckon_target_image(size_base)
target_link_libraries(size_base PRIVATE beckon_warnings)

beckon_core_variant(beckon_core_paper)
beckon_core_variant(beckon_core_teach FEATURES STATISTICS MONOTONE REGION SHOWN WALK TAUGHT)

foreach(image paper teach)
  string(TOUPPER ${image} upper)
  foreach(store 0 1)
    if(store)
      set(name size_${image}_store)
    else()
      set(name size_${image})
    endif()
    add_executable(${name} with_engine.cc)
    beckon_target_image(${name})
    target_link_libraries(${name} PRIVATE beckon_core_${image} beckon_warnings)
    target_compile_definitions(${name} PRIVATE BECKON_SIZE_IMAGE_${upper}=1 BECKON_SIZE_WITH_STORE=${store})
    if(image STREQUAL paper)
      target_compile_definitions(${name} PRIVATE BECKON_SIZE_IMAGE_TEACH=0)
    else()
      target_compile_definitions(${name} PRIVATE BECKON_SIZE_IMAGE_PAPER=0)
    endif()
  endforeach()
endforeach()
