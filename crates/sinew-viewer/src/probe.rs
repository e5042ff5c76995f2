//! Looking for a graphics device before bevy's renderer starts (which panics without one):
//! tests use it to report themselves skipped with the reason instead of failing obscurely.

/// A device the renderer can use, as wgpu describes it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Device {
    /// The adapter's name (`llvmpipe (LLVM 15.0.6, 256 bits)` for Mesa's lavapipe).
    pub name: String,
    /// Its kind (`Cpu` for a software renderer).
    pub kind: String,
    /// The driver's own description.
    pub driver: String,
}

/// The Vulkan devices present, or why none can be listed.
pub fn vulkan_devices() -> Vec<Device> {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
    descriptor.backends = wgpu::Backends::VULKAN;
    let instance = wgpu::Instance::new(descriptor);
    let adapters = bevy::tasks::block_on(instance.enumerate_adapters(wgpu::Backends::VULKAN));
    adapters
        .iter()
        .map(|a| {
            let info = a.get_info();
            Device { name: info.name, kind: format!("{:?}", info.device_type), driver: format!("{} {}", info.driver, info.driver_info) }
        })
        .collect()
}

/// Whether rendering will be in software: no Vulkan device, or only CPU ones (lavapipe).
pub fn software_only() -> bool {
    vulkan_devices().iter().all(|d| d.kind == "Cpu")
}
