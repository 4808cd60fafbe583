# tests/vm.mk: the vcan runner. tests/vm/with-vcan CMD... runs CMD with a real SocketCAN vcan0
# (natively, or in a QEMU VM booting a stock Debian kernel); see tests/vm/README.md.
# `make vm-image` fetches the kernel once and builds the initramfs under $(BUILD)/vm/; the runner
# also builds them itself on first use. Recipes that call the runner see WITH_VCAN_DIR and
# VM_ACCEL from here.

VM_DIR := $(BUILD)/vm
export WITH_VCAN_DIR := $(abspath $(VM_DIR))
export VM_ACCEL
VM_IMAGE_STAMP := $(VM_DIR)/image.stamp

## make vm-image  fetch the VM kernel and build the initramfs of tests/vm/with-vcan once
.PHONY: vm-image
vm-image: $(VM_IMAGE_STAMP)

# The stamp holds build-image.sh's KERNEL=/INITRD= lines; the script itself skips what is cached.
$(VM_IMAGE_STAMP): tests/vm/build-image.sh tests/vm/init
	$(call say,VM,$(VM_DIR))
	@mkdir -p $(@D)
	$(Q)tests/vm/build-image.sh $(WITH_VCAN_DIR) >$@.tmp && mv $@.tmp $@

TEST_SUITES += tests/vm/test_with_vcan.sh
TEST_DEPS += $(VM_IMAGE_STAMP)
