# Per-target compile settings shared by every cobuild target.
function(cobuild_target_settings target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # Bit-identical runs need the same floating point on every build: no fused multiply-add.
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference
    -Wimplicit-fallthrough -Wformat=2 -ffp-contract=off)
  # The libraries are position-independent (the recorder module links them): let GCC inline and
  # clone as it would in an executable instead of assuming every function may be interposed.
  target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  if(COBUILD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(COBUILD_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()

# Test and bench code is held to the same floating point rule but lighter warnings.
function(cobuild_aux_settings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -ffp-contract=off)
  if(COBUILD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(COBUILD_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()
