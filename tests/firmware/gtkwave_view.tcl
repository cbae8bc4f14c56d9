# GTKWave (Debian gtkwave) script for docs/gtkwave.png: the AeroShield sketch's pins and buses and the
# plant's angle of one --vcd trace on one screen, three 10 ms control cycles. Run by gtkwave_screenshot.sh.
set sigs [list mcu.uart0.rx mcu.uart0.rx_byte mcu.uart0.tx mcu.uart0.tx_byte mcu.twi.scl mcu.twi.sda mcu.twi.as5600.value \
              mcu.d5 mcu.d5_duty plant.u_vrms plant.theta_deg]
gtkwave::addSignalsFromList $sigs
gtkwave::highlightSignalsFromList [list plant.theta_deg plant.u_vrms]
gtkwave::/Edit/Data_Format/Analog/Step
gtkwave::/Edit/Insert_Analog_Height_Extension
gtkwave::/Edit/UnHighlight_All
gtkwave::setZoomRangeTimes 2400000000 2432000000
gtkwave::/File/Grab_To_File $::env(HILBENCH_GTKWAVE_PNG)
gtkwave::/File/Quit
