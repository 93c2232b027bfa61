# firmware_qemu_matches_host: runs the cross-check program natively and on the emulated
# STM32F405 (Cortex-M4F), then compares the two outputs (tools/compare_outputs.cpp).
# -icount shift=0 makes QEMU's virtual clock advance 1 ns per instruction, which the program
# turns into instruction counts per inference (see qemu/platform_qemu.c).
foreach(variable HOST COMPARE QEMU ELF OUT)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "run_qemu_test.cmake needs -D${variable}=...")
  endif()
endforeach()

execute_process(COMMAND ${HOST} OUTPUT_FILE ${OUT}/host_output.txt RESULT_VARIABLE host_status TIMEOUT 120)
if(NOT host_status EQUAL 0)
  message(FATAL_ERROR "host run of the cross-check program failed (${host_status}), see ${OUT}/host_output.txt")
endif()

# Semihosting output goes to a file chardev: with -nographic QEMU would otherwise write it
# to the controlling terminal, past any redirection.
string(REPLACE "|" ";" elfs "${ELF}")
foreach(elf IN LISTS elfs)
  get_filename_component(name ${elf} NAME_WE)
  set(output ${OUT}/${name}_qemu_output.txt)
  file(REMOVE ${output})
  execute_process(
    COMMAND ${QEMU} -M netduinoplus2 -nographic -monitor none -serial null
            -chardev file,id=semihosting,path=${output}
            -semihosting-config enable=on,target=native,chardev=semihosting
            -icount shift=0 -kernel ${elf}
    INPUT_FILE /dev/null OUTPUT_FILE ${OUT}/${name}_qemu_stdout.txt ERROR_FILE ${OUT}/${name}_qemu_stderr.txt
    RESULT_VARIABLE qemu_status TIMEOUT 240)
  if(NOT qemu_status EQUAL 0)
    file(READ ${OUT}/${name}_qemu_stderr.txt qemu_stderr)
    message(FATAL_ERROR "QEMU run of ${name} failed (${qemu_status}); output in ${output}\n${qemu_stderr}")
  endif()
  message("${name}: Cortex-M4F (QEMU netduinoplus2) against the host")
  execute_process(COMMAND ${COMPARE} ${OUT}/host_output.txt ${output} 1e-5 RESULT_VARIABLE compare_status)
  if(NOT compare_status EQUAL 0)
    message(FATAL_ERROR "the Cortex-M4F run of ${name} does not match the host (outputs in ${OUT})")
  endif()
endforeach()
