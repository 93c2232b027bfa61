# firmware_arm_size: flash and RAM of the controller plus policy as cross-compiled for the
# Crazyflie's Cortex-M4F (what the firmware gains by linking them), for the cross-check's
# flags (-O2) and the firmware's (-Os); the whole QEMU programs; and the stack the policy
# step needs (GCC -fstack-usage). Fails when controller and policy would not fit comfortably
# beside the stock firmware.
string(REPLACE "|" ";" elfs "${ELF}")

function(report variant objects_argument)
  string(REPLACE "|" ";" objects "${objects_argument}")
  execute_process(COMMAND ${SIZE} -t ${objects} OUTPUT_VARIABLE size_objects RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${SIZE} failed on the ${variant} controller objects")
  endif()
  message("[${variant}] controller + policy objects (arm-none-eabi-size; flash = text + data, RAM = data + bss):\n${size_objects}")
  # The "(TOTALS)" line: text data bss dec hex
  string(REGEX MATCH "([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)[ \t]+[0-9]+[ \t]+[0-9a-f]+[ \t]+\\(TOTALS\\)" totals "${size_objects}")
  if(NOT totals)
    message(FATAL_ERROR "could not read the totals of arm-none-eabi-size")
  endif()
  math(EXPR flash "${CMAKE_MATCH_1} + ${CMAKE_MATCH_2}")
  math(EXPR ram "${CMAKE_MATCH_2} + ${CMAKE_MATCH_3}")
  message("[${variant}] controller + policy: flash ${flash} bytes, static RAM ${ram} bytes")

  file(GLOB usage_files ${DIR}/${variant}/*.su)
  set(stack_report "")
  foreach(file IN LISTS usage_files)
    file(STRINGS ${file} lines)
    foreach(line IN LISTS lines)
      if(line MATCHES ":(rotorlab_controller_step|run_policy|evaluate|rotorlab_policy_eval|rotorlab_policy_dense|rotorlab_observation_state|compute_reference|rotorlab_figure_eight)[ \t]")
        string(APPEND stack_report "  ${line}\n")
      endif()
    endforeach()
  endforeach()
  message("[${variant}] stack frames (bytes) on the policy step's call chain:\n${stack_report}")

  # Budgets: the STM32F405 has 1 MB of flash and 192 KB of RAM, shared with the stock
  # firmware; the paper's network alone is ~55 KB of weights.
  if(flash GREATER 131072)
    message(FATAL_ERROR "[${variant}] controller + policy take ${flash} bytes of flash, more than the 128 KB budget")
  endif()
  if(ram GREATER 8192)
    message(FATAL_ERROR "[${variant}] controller + policy take ${ram} bytes of RAM, more than the 8 KB budget")
  endif()
endfunction()

report(o2 "${O2_OBJECTS}")
report(firmware "${FIRMWARE_OBJECTS}")
foreach(elf IN LISTS elfs)
  execute_process(COMMAND ${SIZE} ${elf} OUTPUT_VARIABLE size_elf)
  message("Whole QEMU cross-check program (startup, scenario and recorded data included):\n${size_elf}")
endforeach()
