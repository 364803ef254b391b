# Optimisers, scheduler/broker, campaign store and client API (library). The tcopt command
# that uses it is cli/.
# optimise/: the optimisation engine (moving penalty + NLopt, pagmo population methods).
# dashboard/: the HTTP dashboard and the snapshots it reads.
# report/: tcopt report, the seed study reproduced (docs/results.md).
file(GLOB TCOPT_COORDINATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/optimise/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/*.cc)
add_library(tcopt_coordinator STATIC ${TCOPT_COORDINATOR_SOURCES})
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
# dashboard/: the read-only HTTP dashboard (Debian's libcpp-httplib-dev).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_include_directories(tcopt_coordinator PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tcopt_coordinator PUBLIC tcopt_evaluation tcopt_transport tcopt_proto tcopt_common
  NLopt::nlopt cppzmq SQLite::SQLite3 spdlog::spdlog)
# pagmo stays out of the public headers: only optimise/population*.cc include it.
target_link_libraries(tcopt_coordinator PRIVATE tcopt_pagmo PkgConfig::SODIUM PkgConfig::HTTPLIB)

