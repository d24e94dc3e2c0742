# One strict warning list for every apmap target (google/benchmark habit), -Werror unless
# APMAP_WERROR=OFF. Third-party headers are included as SYSTEM so they do not trip it.
add_library(apmap_warnings INTERFACE)
target_compile_options(apmap_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
    -Wold-style-cast -Wnon-virtual-dtor -Woverloaded-virtual -Wformat=2 -Wimplicit-fallthrough
    -Wnull-dereference -Wmissing-declarations -Wcast-qual -Wundef>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wstrict-prototypes>
  $<$<BOOL:${APMAP_WERROR}>:-Werror>)

add_library(apmap_sanitize INTERFACE)
if(APMAP_SANITIZE)
  target_compile_options(apmap_sanitize INTERFACE -fsanitize=address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(apmap_sanitize INTERFACE -fsanitize=address,undefined)
endif()
