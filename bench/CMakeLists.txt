# Benchmarks (Google Benchmark): one executable per *_bench.cc. Not run by ctest.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE tcopt_common benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE TCOPT_SOURCE_DIR="${TCOPT_SOURCE_DIR}")
  # Benchmarks of the optimisation engine (optimise_*) and of the evaluation service
  # (service_*) need the optimisers' and the client's libraries; the service ones also start
  # the tcopt binary.
  if(name MATCHES "^(optimise|service)")
    target_link_libraries(${name} PRIVATE tcopt_client tcopt_optimise)
  endif()
  if(name MATCHES "^service")
    target_compile_definitions(${name} PRIVATE TCOPT_BINARY="$<TARGET_FILE:tcopt>")
    add_dependencies(${name} tcopt)
  endif()
endforeach()

# The objective's noise along lines in coefficient space (a timed command with its own main,
# docs/model.md "Noise of the objective").
add_executable(objective_noise ${CMAKE_CURRENT_SOURCE_DIR}/objective_noise.cc)
target_link_libraries(objective_noise PRIVATE tcopt_common)
target_compile_definitions(objective_noise PRIVATE TCOPT_SOURCE_DIR="${TCOPT_SOURCE_DIR}")
