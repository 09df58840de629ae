# Common compile options for every dynstab target: dynstab_options(<target>).
add_library(dynstab_options INTERFACE)
target_compile_options(dynstab_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(DYNSTAB_SANITIZE)
  target_compile_options(dynstab_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(dynstab_options INTERFACE -fsanitize=address,undefined)
endif()
