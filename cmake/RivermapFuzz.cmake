# The fuzz build (RIVERMAP_FUZZ=ON): every target of the project compiled for libFuzzer's coverage and with
# AddressSanitizer and UndefinedBehaviorSanitizer (undefined behaviour stops the run), so that the harnesses
# find faults inside the libraries, not only in their own code. Only clang has libFuzzer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RIVERMAP_FUZZ needs clang: configure with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()
set(RIVERMAP_SANITIZE "-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer")
set(CMAKE_C_FLAGS "${CMAKE_C_FLAGS} ${RIVERMAP_SANITIZE} -fsanitize=fuzzer-no-link")
set(CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${RIVERMAP_SANITIZE} -fsanitize=fuzzer-no-link")
set(CMAKE_EXE_LINKER_FLAGS "${CMAKE_EXE_LINKER_FLAGS} ${RIVERMAP_SANITIZE}")
