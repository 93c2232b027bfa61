# Out-of-tree build of the rotorlab policy controller against a crazyflie-firmware checkout:
#   make CRAZYFLIE_BASE=/path/to/crazyflie-firmware                              # Crazyflie 2.x -> build/cf2.bin
#   make CRAZYFLIE_BASE=/path/to/crazyflie-firmware AIRFRAME=crazyflie_brushless  # 2.1 Brushless -> build/cf21bl.bin
#   make cload                          # flash over the radio (cfloader)
# The trained policy goes to policy/rotorlab_policy.h (copy DIR/policy.h from `rotorlab train`);
# it must have been trained for AIRFRAME (`rotorlab train --model AIRFRAME`).

CRAZYFLIE_BASE ?= $(abspath $(CURDIR)/../../crazyflie-firmware)

POLICY_HEADER := $(CURDIR)/policy/rotorlab_policy.h
ifeq ($(wildcard $(POLICY_HEADER)),)
$(error $(POLICY_HEADER) is missing: copy the header written by `rotorlab train --out DIR` (DIR/policy.h) or `rotorlab export` there)
endif
AIRFRAME ?= crazyflie
HEADER_AIRFRAME := $(shell sed -n 's/^\#define ROTORLAB_POLICY_AIRFRAME "\(.*\)"$$/\1/p' $(POLICY_HEADER))
ifneq ($(HEADER_AIRFRAME),$(AIRFRAME))
$(error $(POLICY_HEADER) was trained for airframe "$(HEADER_AIRFRAME)", this build is for AIRFRAME=$(AIRFRAME); train with `rotorlab train --model $(AIRFRAME)` or build with AIRFRAME=$(HEADER_AIRFRAME))
endif
ifeq ($(AIRFRAME),crazyflie_brushless)
EXTRA_CFLAGS += -DROTORLAB_AIRFRAME_CRAZYFLIE_BRUSHLESS
else ifneq ($(AIRFRAME),crazyflie)
$(error AIRFRAME must be crazyflie or crazyflie_brushless, got $(AIRFRAME))
endif
ifeq ($(wildcard $(CRAZYFLIE_BASE)/tools/make/oot.mk),)
$(error CRAZYFLIE_BASE=$(CRAZYFLIE_BASE) is not a crazyflie-firmware checkout (no tools/make/oot.mk))
endif

EXTRA_CFLAGS += -I$(CURDIR)/src -I$(CURDIR)/policy
# The policy's two 64-float hidden-layer buffers go to .bss instead of the stabiliser task's
# stack, which is only a few hundred words: the policy runs in that one task, so reentrancy
# is not needed.
EXTRA_CFLAGS += -DROTORLAB_POLICY_BUFFER_STORAGE=static

# The app's configuration, plus the platform's for the Brushless (platform/*.config).
ifeq ($(AIRFRAME),crazyflie)
OOT_CONFIG := $(CURDIR)/app-config
else
OOT_CONFIG := $(CURDIR)/build/app-config-$(AIRFRAME)
$(shell mkdir -p $(CURDIR)/build && cat $(CURDIR)/app-config $(CURDIR)/platform/$(AIRFRAME).config > $(OOT_CONFIG))
endif

include $(CRAZYFLIE_BASE)/tools/make/oot.mk
