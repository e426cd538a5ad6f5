# A firmware that compiles hsart's sources with its own (plain Make).
#   make            # minimal.elf for QEMU's mps2-an385 (Cortex-M3)
#   make run        # run it under QEMU (a fault would hang: hence the timeout)
#   make CPPFLAGS=-DHSART_WEIGHT_BITS=16   # hsart's compile-time options (include/hsart/options.h)
HSART ?= ../..
CC = arm-none-eabi-gcc
CPU = -mcpu=cortex-m3 -mthumb
CFLAGS = -std=c99 -Os $(CPU) -ffunction-sections -fdata-sections -I$(HSART)/include
CPPFLAGS ?=
LDFLAGS = $(CPU) --specs=nano.specs --specs=rdimon.specs \
          -Wl,--gc-sections -Wl,--section-start=.vectors=0x0 -Wl,--undefined=vectors
HSART_SOURCES = $(wildcard $(HSART)/src/*.c)

minimal.elf: main.c startup.c $(HSART_SOURCES)
	$(CC) $(CPPFLAGS) $(CFLAGS) $(LDFLAGS) main.c startup.c $(HSART_SOURCES) -o $@

run: minimal.elf
	timeout 60 qemu-system-arm -M mps2-an385 -cpu cortex-m3 -nographic \
	  -semihosting-config enable=on,target=native -kernel minimal.elf

clean:
	rm -f minimal.elf

.PHONY: run clean
