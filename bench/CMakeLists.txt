add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE vkinsitu_render nlohmann_json::nlohmann_json CLI11::CLI11)
