# The taught-map firmware (plain Make, as examples/minimal): a memory that boots
# from a map in flash and learns on top of it, with examples/minimal/startup.c.
#   build/map.c, build/map.h, build/descriptors.h: generated first, by the
#                   commands of docs/firmware.md ("A taught map in flash")
#   make            # build/taught-map.elf for QEMU's mps2-an385 (Cortex-M3)
#   make run        # run it under QEMU (a fault would hang: hence the timeout)
HSART ?= ../..
CC = arm-none-eabi-gcc
CPU = -mcpu=cortex-m3 -mthumb
CFLAGS = -std=c99 -Os $(CPU) -ffunction-sections -fdata-sections -I$(HSART)/include -Ibuild
CPPFLAGS ?=
LDFLAGS = $(CPU) --specs=nano.specs --specs=rdimon.specs \
          -Wl,--gc-sections -Wl,--section-start=.vectors=0x0 -Wl,--undefined=vectors
HSART_SOURCES = $(wildcard $(HSART)/src/*.c)
SOURCES = main.c ../minimal/startup.c build/map.c

build/taught-map.elf: $(SOURCES) build/map.h build/descriptors.h $(HSART_SOURCES)
	$(CC) $(CPPFLAGS) $(CFLAGS) $(LDFLAGS) $(SOURCES) $(HSART_SOURCES) -o $@

build/map.c build/map.h build/descriptors.h:
	@echo "$@ is missing: generate it with the commands of docs/firmware.md (A taught map in flash)" >&2
	@exit 1

run: build/taught-map.elf
	timeout 60 qemu-system-arm -M mps2-an385 -cpu cortex-m3 -nographic \
	  -semihosting-config enable=on,target=native -kernel build/taught-map.elf

clean:
	rm -rf build

.PHONY: run clean
