#pragma once
// The simavr headers in one place. They are C, included as SYSTEM headers (they use zero-length arrays
// and GNU extensions that -Wpedantic rejects), and only the files of server/firmware/ include this.
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_gdb.h>
#include <sim_hex.h>
#include <sim_irq.h>
#include <sim_io.h>
#include <avr_adc.h>
#include <avr_ioport.h>
#include <avr_twi.h>
#include <avr_uart.h>
