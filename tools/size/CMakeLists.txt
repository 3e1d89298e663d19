# Size-check pair (Pigweed size_report style): base.elf is the board runtime with an empty
# main, with_engine.elf adds one production engine fed with volatile input. tools/size_report
# reads both (arm-none-eabi-size -A), the .su / .ci files of the core and of with_engine, and
# prints flash, static RAM and worst-case stack of the engine calls against the budgets.
# Both link with the heap guard (beckon::port).
add_executable(size_base base.cc)
beckon_target_image(size_base)
target_link_libraries(size_base PRIVATE beckon_warnings)

add_executable(size_with_engine with_engine.cc)
beckon_target_image(size_with_engine)
target_link_libraries(size_with_engine PRIVATE beckon::core beckon_warnings)

# The same image with model save / load through the two-slot store (engine + image + store).
add_executable(size_with_store with_engine.cc)
beckon_target_image(size_with_store)
target_link_libraries(size_with_store PRIVATE beckon::core beckon_warnings)
target_compile_definitions(size_with_store PRIVATE BECKON_SIZE_WITH_STORE=1)
