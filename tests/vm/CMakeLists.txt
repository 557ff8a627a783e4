# SPDX-License-Identifier: MIT
# The live kiosk on real kernel input devices (uinput + evdev) in a QEMU VM: tests/vm/run and
# tests/vm/README.md. Label "vm"; `ctest -LE vm` leaves them out. Each scenario boots its own
# VM (plain emulation, one core); vm_prepare builds the initramfs once. Where the VM cannot
# run (no QEMU and no way to install it) they are reported as skipped, with the reason.
if(SKETCHMO_SANITIZE OR SKETCHMO_TSAN)
  set(_vm_default OFF)  # the VM tests run the Release kiosk; a sanitizer build under TCG is slow
else()
  set(_vm_default ON)
endif()
option(SKETCHMO_VM_TESTS "Run the kiosk in a QEMU VM on uinput devices (ctest label vm)"
       ${_vm_default})

set(_vm_run ${CMAKE_CURRENT_SOURCE_DIR}/run)
if(NOT SKETCHMO_VM_TESTS)
  add_test(NAME vm_tests_off
           COMMAND sh -c "echo 'SKIPPED: the VM tests are off in this tree (SKETCHMO_VM_TESTS=OFF; on by default in Release)'; exit 77")
  set_tests_properties(vm_tests_off PROPERTIES LABELS vm SKIP_RETURN_CODE 77)
  return()
endif()

set(_vm_work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${_vm_work})

add_test(NAME vm_prepare
         COMMAND ${_vm_run} prepare ${_vm_work} $<TARGET_FILE:sketchmo-kiosk>
                 $<TARGET_FILE:sketchmo-build>)
set_tests_properties(vm_prepare PROPERTIES LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 900
                     FIXTURES_SETUP vm_initramfs)

# vm_scenario(NAME SCENARIO [ARGS]): one VM boot running scenarios.sh's scenario_SCENARIO.
function(vm_scenario name scenario)
  set(args "${ARGN}")
  string(REPLACE ";" "," args "${args}")
  add_test(NAME ${name}
           COMMAND ${_vm_run} one ${_vm_work} $<TARGET_FILE:sketchmo-kiosk> ${scenario} ${args})
  set_tests_properties(${name} PROPERTIES LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 600
                       FIXTURES_REQUIRED vm_initramfs)
endfunction()

# Every real tablet recording of tests/data/pen, in groups of about the same replay time.
vm_scenario(vm_recordings_cintiq_13hd_long recordings
            pen/wacom-cintiq_13hd_long_session-evemu_devices.evemu)
vm_scenario(vm_recordings_cintiq_22hdt_long recordings
            pen/wacom-cintiq_22hdt_pen_long_session-evemu_devices.evemu)
vm_scenario(vm_recordings_pens_a recordings
            pen/genius-easypen_i405x_hover-evemu_devices.evemu
            pen/uclogic-wp5540u_pen_stroke-evemu_devices.evemu
            pen/wacom-cintiq_12wx_pen_eraser-evemu_devices.evemu
            pen/wacom-cintiq_13hd_touch_pen_taps-evemu_devices.evemu
            pen/wacom-dth2242_pen_strokes-evemu_devices.evemu)
vm_scenario(vm_recordings_pens_b recordings
            pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu
            pen/wacom-intuos4_6x9_stylus_move-evemu_devices.evemu
            pen/wacom-intuos4_6x9_stylus_tap-evemu_devices.evemu
            pen/wacom-intuos5_touch_l_pen_lens_cursor_drag-evemu_devices.evemu
            pen/wacom-intuos5_touch_m_pen_hover_expresskeys-xorg_integration_tests.evemu
            pen/wacom-isdv4_4200_dell_canvas_pen-evemu_devices.evemu)
vm_scenario(vm_recordings_touch_screens recordings
            pen/touch-fallback/advanced_silicon-cooltouch_dell_canvas_touch-evemu_devices.evemu
            pen/touch-fallback/atmel-maxtouch_1_finger_drag-evemu_devices.evemu
            pen/touch-fallback/egalax-usb_touchcontroller_single_touch-evemu_devices.evemu
            pen/touch-fallback/elan-cando_windows7_1_finger_drag-evemu_devices.evemu
            pen/touch-fallback/n_trig-multitouch_1_finger_drag-evemu_devices.evemu
            pen/touch-fallback/wacom-dth2242_finger-evemu_devices.evemu)
vm_scenario(vm_unplug_mid_stroke unplug)
vm_scenario(vm_syn_dropped syn_dropped)
vm_scenario(vm_replug replug)
vm_scenario(vm_grab grab)
vm_scenario(vm_two_devices two_devices)
vm_scenario(vm_unprivileged unprivileged)

# The longest first, so that two at a time finish about together.
set_tests_properties(vm_recordings_pens_a vm_recordings_pens_b vm_recordings_touch_screens
                     vm_recordings_cintiq_13hd_long
                     vm_recordings_cintiq_22hdt_long PROPERTIES COST 1000)
