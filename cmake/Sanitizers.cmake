# SW_SANITIZE=ON builds everything with AddressSanitizer and UndefinedBehaviorSanitizer.
# It is applied globally (not per target) so that GoogleTest and every library agree on
# the instrumented allocator.
option(SW_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

if(SW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
