# Our own AVR firmware (Arduino Uno, ATmega328P 16 MHz), built with avr-gcc against Debian's
# arduino-core-avr: the Arduino core, HardwareSerial and Wire go into one static library, each sketch is
# linked against it into NAME.elf and NAME.hex. Optional: without avr-gcc or the Arduino core, nothing
# here is defined (HILBENCH_AVR_FIRMWARE stays OFF) and the rest of the project builds as before.
#
# The project's own C/C++ toolchain is the host's, so the AVR objects are custom commands, not targets
# of a second language.
# Included once, from the top level or (whichever comes first) from tests/firmware.
set_property(GLOBAL PROPERTY HILBENCH_AVR_FIRMWARE_INCLUDED TRUE)

set(HILBENCH_ARDUINO_AVR_DIR /usr/share/arduino/hardware/arduino/avr CACHE PATH "Debian arduino-core-avr hardware folder")
find_program(AVR_GCC avr-gcc)
find_program(AVR_GXX avr-g++)
find_program(AVR_AR avr-gcc-ar NAMES avr-gcc-ar avr-ar)
find_program(AVR_OBJCOPY avr-objcopy)
if(NOT AVR_GCC OR NOT AVR_GXX OR NOT AVR_AR OR NOT AVR_OBJCOPY OR NOT EXISTS ${HILBENCH_ARDUINO_AVR_DIR}/cores/arduino/Arduino.h)
  message(STATUS "hilbench: AVR firmware not built (needs gcc-avr, avr-libc and arduino-core-avr)")
  set(HILBENCH_AVR_FIRMWARE OFF CACHE INTERNAL "")
  return()
endif()
set(HILBENCH_AVR_FIRMWARE ON CACHE INTERNAL "")

set(_core ${HILBENCH_ARDUINO_AVR_DIR}/cores/arduino)
set(_wire ${HILBENCH_ARDUINO_AVR_DIR}/libraries/Wire/src)
set(_out ${CMAKE_CURRENT_BINARY_DIR})
# The flags of the IDE's "Arduino Uno" board (platform.txt, boards.txt), without LTO.
set(_target_flags -mmcu=atmega328p -DF_CPU=16000000L -DARDUINO=10819 -DARDUINO_AVR_UNO -DARDUINO_ARCH_AVR)
set(_includes -I${_core} -I${HILBENCH_ARDUINO_AVR_DIR}/variants/standard -I${_wire} -I${_wire}/utility)
set(_common -Os -g -ffunction-sections -fdata-sections ${_target_flags} ${_includes})
set(_cflags -std=gnu11 ${_common})
set(_cxxflags -std=gnu++11 -fpermissive -fno-exceptions -fno-threadsafe-statics ${_common})

# avr_compile(OBJ SRC WARNINGS...): one object file.
function(avr_compile obj src)
  get_filename_component(ext ${src} LAST_EXT)
  if(ext STREQUAL ".c")
    set(cmd ${AVR_GCC} ${_cflags})
  elseif(ext STREQUAL ".S")
    set(cmd ${AVR_GCC} -x assembler-with-cpp ${_target_flags} ${_includes})
  else()
    set(cmd ${AVR_GXX} ${_cxxflags})
  endif()
  add_custom_command(OUTPUT ${obj} COMMAND ${cmd} ${ARGN} -c ${src} -o ${obj} DEPENDS ${src} VERBATIM)
endfunction()

# The core and the two libraries the sketches use (third-party code: no warnings of ours apply).
set(_core_sources
  ${_core}/wiring.c ${_core}/wiring_analog.c ${_core}/wiring_digital.c ${_core}/wiring_pulse.c ${_core}/wiring_pulse.S
  ${_core}/wiring_shift.c ${_core}/hooks.c ${_core}/WInterrupts.c
  ${_core}/HardwareSerial.cpp ${_core}/HardwareSerial0.cpp ${_core}/Print.cpp ${_core}/Stream.cpp ${_core}/WString.cpp
  ${_core}/WMath.cpp ${_core}/abi.cpp ${_core}/new.cpp ${_core}/main.cpp
  ${_wire}/Wire.cpp ${_wire}/utility/twi.c)
set(_core_objects)
foreach(src IN LISTS _core_sources)
  get_filename_component(name ${src} NAME)
  set(obj ${_out}/core/${name}.o)
  set(extra)
  if(name STREQUAL "WString.cpp")
    # The core expects avr-gcc 7's <float.h>; Debian's avr-gcc 5 lacks DECIMAL_DIG (9 for a 32-bit double).
    set(extra -DDECIMAL_DIG=9)
  endif()
  avr_compile(${obj} ${src} -w ${extra})
  list(APPEND _core_objects ${obj})
endforeach()
file(MAKE_DIRECTORY ${_out}/core)
set(HILBENCH_AVR_CORE ${_out}/libarduino_uno_core.a)
add_custom_command(OUTPUT ${HILBENCH_AVR_CORE}
  COMMAND ${CMAKE_COMMAND} -E rm -f ${HILBENCH_AVR_CORE}
  COMMAND ${AVR_AR} rcs ${HILBENCH_AVR_CORE} ${_core_objects}
  DEPENDS ${_core_objects} VERBATIM)

# hilbench_avr_sketch(NAME SOURCE [DEFINES...]): NAME.elf and NAME.hex in this build folder.
set(HILBENCH_AVR_IMAGES)
function(hilbench_avr_sketch name source)
  set(defines)
  foreach(d IN LISTS ARGN)
    list(APPEND defines -D${d})
  endforeach()
  set(obj ${_out}/${name}.o)
  avr_compile(${obj} ${source} -Wall -Wextra -Werror ${defines})
  add_custom_command(OUTPUT ${_out}/${name}.elf ${_out}/${name}.hex
    COMMAND ${AVR_GXX} -mmcu=atmega328p -Os -Wl,--gc-sections ${obj} ${HILBENCH_AVR_CORE} -lm -o ${_out}/${name}.elf
    COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom ${_out}/${name}.elf ${_out}/${name}.hex
    DEPENDS ${obj} ${HILBENCH_AVR_CORE} VERBATIM)
  set(HILBENCH_AVR_IMAGES ${HILBENCH_AVR_IMAGES} ${_out}/${name}.elf ${_out}/${name}.hex PARENT_SCOPE)
endfunction()

hilbench_avr_sketch(aeroshield_mcu ${CMAKE_CURRENT_SOURCE_DIR}/aeroshield_mcu/aeroshield_mcu.cpp)
# The build the seed timed its 3.156 ms cycle with.
hilbench_avr_sketch(aeroshield_mcu_115200 ${CMAKE_CURRENT_SOURCE_DIR}/aeroshield_mcu/aeroshield_mcu.cpp AEROSHIELD_BAUD=115200UL)
# A controller that plays the host (PID at 20 ms), and Blink, which never opens its UART.
hilbench_avr_sketch(pid_controller ${CMAKE_CURRENT_SOURCE_DIR}/pid_controller/pid_controller.cpp)
hilbench_avr_sketch(blink ${CMAKE_CURRENT_SOURCE_DIR}/blink/blink.cpp)

add_custom_target(hilbench_avr_firmware ALL DEPENDS ${HILBENCH_AVR_IMAGES})
set(HILBENCH_AVR_FIRMWARE_DIR ${_out} CACHE INTERNAL "where NAME.elf / NAME.hex are built")
