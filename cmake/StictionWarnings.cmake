# Warnings for the project's own targets only (third-party headers are SYSTEM).
function(stiction_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wimplicit-fallthrough -Wformat=2 -Wmissing-declarations)
  if(STICTION_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
