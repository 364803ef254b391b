# The optimisers (library): the moving penalty with NLopt's local methods, Powell with
# parallel line searches, pagmo's population methods and asynchronous DE. They know the
# evaluations only through the BatchEvaluator interface (batch_evaluator.h), so whoever runs
# them (a client, the coordinator) supplies the evaluations. Design limits held as constraints
# are measured on the curve's geometry with alignment/ (design_limit_terms.h).
file(GLOB TCOPT_OPTIMISE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(tcopt_optimise STATIC ${TCOPT_OPTIMISE_SOURCES})
target_include_directories(tcopt_optimise PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tcopt_optimise PUBLIC tcopt_common tcopt_alignment NLopt::nlopt spdlog::spdlog)
# pagmo stays out of the public headers: only population*.cc include it.
target_link_libraries(tcopt_optimise PRIVATE tcopt_pagmo)
