# Plain C11 program over the C API (apmap_nav.h must compile as C with -Werror).
add_executable(apmap_capi_test capi_test.c)
set_target_properties(apmap_capi_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF LINKER_LANGUAGE CXX)
target_compile_options(apmap_capi_test PRIVATE -Wall -Wextra -Werror)
target_link_libraries(apmap_capi_test PRIVATE apmap::capi apmap_warnings apmap_sanitize m)
add_test(NAME capi.c_program COMMAND apmap_capi_test)
