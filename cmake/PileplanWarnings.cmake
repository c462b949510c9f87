# Warnings and sanitizers applied to pileplan's own targets only.
function(pileplan_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # GCC 12 reports -Wrestrict falsely inside std::string's operator+ at -O2 (GCC bug 105329).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(PILEPLAN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Under ASan Eigen switches to its own aligned allocator, while Debian's PCL (not sanitized)
# uses malloc's: an Eigen buffer allocated on one side and freed on the other is then a
# bad free. glibc's malloc is 16-byte aligned already, so Eigen may use it directly.
if(PILEPLAN_SANITIZE OR PILEPLAN_FUZZ)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(PILEPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
