# the DEM core: physics, integration, filtration analysis. Knows nothing of gRPC or SQLite;
# it reads the scene and writes samples/results as protobuf messages (magfilt_proto).
file(GLOB_RECURSE CORE_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(magfilt_core STATIC ${CORE_SRCS})
target_include_directories(magfilt_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(magfilt_core PUBLIC magfilt_proto Eigen3::Eigen Threads::Threads)
if(NOT MAGFILT_FUZZ)
  target_compile_options(magfilt_core PRIVATE -O3)
endif()
# sqrt as one instruction, and loops with selects vectorized (the batched contact law,
# terms/contact_batch.h): errno is never read and no floating-point trap is enabled, so
# the results are the same; neither allows a value-changing transformation
target_compile_options(magfilt_core PRIVATE -fno-math-errno -fno-trapping-math)
