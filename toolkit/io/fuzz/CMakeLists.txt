# libFuzzer targets (configure with CC=clang CXX=clang++ -DTAGALONG_FUZZ=ON;
# run them with toolkit/io/fuzz/run.sh). The parsers' modules (core, io) are compiled
# again here with -fsanitize=fuzzer-no-link,address so that libFuzzer sees
# their coverage and ASan their memory errors; the rest of the toolkit is not
# needed.
file(GLOB FUZZ_LIB_SOURCES ${CMAKE_SOURCE_DIR}/toolkit/core/*.cpp ${CMAKE_SOURCE_DIR}/toolkit/io/*.cpp)
list(FILTER FUZZ_LIB_SOURCES EXCLUDE REGEX "_cmd\\.cpp$")
add_library(tagalong_fuzzlib STATIC ${FUZZ_LIB_SOURCES})
foreach(prop INCLUDE_DIRECTORIES COMPILE_DEFINITIONS LINK_LIBRARIES)
  get_target_property(v tagalong ${prop})
  if(v)
    set_property(TARGET tagalong_fuzzlib PROPERTY ${prop} ${v})
    set_property(TARGET tagalong_fuzzlib PROPERTY INTERFACE_${prop} ${v})
  endif()
endforeach()
target_include_directories(tagalong_fuzzlib PUBLIC ${CMAKE_SOURCE_DIR}/toolkit)
target_compile_options(tagalong_fuzzlib PRIVATE -fsanitize=fuzzer-no-link,address -g)

foreach(t carmen map bag)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE tagalong_fuzzlib)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address -g)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address)
  set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
