# Out-of-tree build of the rotorlab policy controller against a crazyflie-firmware checkout:
#   make CRAZYFLIE_BASE=/path/to/crazyflie-firmware
#   make cload                          # flash over the radio (cfloader)
# The trained policy goes to policy/rotorlab_policy.h (copy DIR/policy.h from `rotorlab train`).

CRAZYFLIE_BASE ?= $(abspath $(CURDIR)/../../crazyflie-firmware)

POLICY_HEADER := $(CURDIR)/policy/rotorlab_policy.h
ifeq ($(wildcard $(POLICY_HEADER)),)
$(error $(POLICY_HEADER) is missing: copy the header written by `rotorlab train --out DIR` (DIR/policy.h) or `rotorlab export` there)
endif
ifeq ($(wildcard $(CRAZYFLIE_BASE)/tools/make/oot.mk),)
$(error CRAZYFLIE_BASE=$(CRAZYFLIE_BASE) is not a crazyflie-firmware checkout (no tools/make/oot.mk))
endif

EXTRA_CFLAGS += -I$(CURDIR)/src -I$(CURDIR)/policy
# The policy's two 64-float hidden-layer buffers go to .bss instead of the stabiliser task's
# stack, which is only a few hundred words: the policy runs in that one task, so reentrancy
# is not needed.
EXTRA_CFLAGS += -DROTORLAB_POLICY_BUFFER_STORAGE=static

OOT_CONFIG := $(CURDIR)/app-config

include $(CRAZYFLIE_BASE)/tools/make/oot.mk
