find_package(benchmark REQUIRED)
file(GLOB FLEXFOLD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Bench.cpp)
foreach(src ${FLEXFOLD_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE flexfold_references benchmark::benchmark)
  if(TARGET flexfold_scenes)
    target_link_libraries(${name} PRIVATE flexfold_scenes)
  endif()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # The source tree, for the shipped scenario and model files (not __FILE__,
  # which a compiler cache may make relative).
  target_compile_definitions(${name} PRIVATE FLEXFOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
