# The physics library: track geometry, wheel/rail contact, vehicle model, simulation.
# It never includes networking; JSON here is only the case and parameter file format.
file(GLOB_RECURSE TCOPT_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(tcopt_common STATIC ${TCOPT_COMMON_SOURCES})
target_include_directories(tcopt_common PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tcopt_common
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::nvecserial_shared)

# The shipped parameter files are compiled in as the defaults of a case that names none, so a
# case is self-contained wherever it runs (a worker has no cases/ folder).
file(READ ${CMAKE_SOURCE_DIR}/cases/vehicles/two-axle-freight-car.json TCOPT_DEFAULT_VEHICLE_JSON)
file(READ ${CMAKE_SOURCE_DIR}/cases/tracks/ballasted-track.json TCOPT_DEFAULT_TRACK_JSON)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/vehicle/default_parameters.cc.in
               ${CMAKE_BINARY_DIR}/generated/default_parameters.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_SOURCE_DIR}/cases/vehicles/two-axle-freight-car.json
             ${CMAKE_SOURCE_DIR}/cases/tracks/ballasted-track.json)
target_sources(tcopt_common PRIVATE ${CMAKE_BINARY_DIR}/generated/default_parameters.cc)

# FASTSIM's wide march kernels: each file alone is compiled for its instruction set and runs
# only where the processor has it (fastsim_march.cc). No contraction into fused
# multiply-adds in any march kernel, so that every kernel gives the same bits.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/contact/fastsim_march_avx2.cc
                              PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/contact/fastsim_march_avx512.cc
                              PROPERTIES COMPILE_OPTIONS "-mavx512f;-ffp-contract=off")
endif()
# The same for the integrator's dense LU and vector and matrix kernels, bit for bit SUNDIALS'
# own (sim/dense_lu.h, sim/sundials_kernels.h).
# And for the track irregularities' generator, whose realisation for a seed must be the same
# bits on every machine (util/deterministic_math.h, track/irregularities.h).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/contact/fastsim_march.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/sim/dense_lu.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/sim/sundials_kernels.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/util/deterministic_math.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/track/irregularity_spectra.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/track/irregularities.cc
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
