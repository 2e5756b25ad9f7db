# Warnings on for our own targets; Simbody/Eigen headers are system includes.
function(handsim_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()
