//! Philox4x32-10 on the device ([`PhiloxKernel`], `shaders/common/rng.wgsl`
//! and `philox.wgsl`), for the cross-backend stream tests: the
//! blocks and f32 uniforms of given counters and keys.

use std::mem::size_of;

use super::context::Gpu;
use super::kernel::{buffer, pipeline, staging, storage, workgroups};
use super::{WORKGROUP_SIZE, shaders};
use crate::error::GpuError;

/// One Philox job: a counter and a key (WGSL `PhiloxJob`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PhiloxJob {
    pub counter: [u32; 4],
    pub key: [u32; 2],
    pub pad: [u32; 2],
}

/// A Philox block and its f32 uniform (WGSL `PhiloxResult`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PhiloxResult {
    pub block: [u32; 4],
    pub uniform: f32,
    pub pad0: u32,
    pub pad1: u32,
    pub pad2: u32,
}

/// Philox4x32-10 on the device (`shaders/common/rng.wgsl`, `shaders/common/philox.wgsl`), for the
/// cross-backend stream tests.
#[derive(Debug)]
pub struct PhiloxKernel {
    gpu: Gpu,
    pipeline: wgpu::ComputePipeline,
}

impl PhiloxKernel {
    pub fn new(gpu: &Gpu) -> Result<Self, GpuError> {
        let source = shaders::philox_source();
        let pipeline = gpu.scoped("shader compilation", || {
            let module = gpu
                .device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some("philox"),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                });
            pipeline(gpu, None, &module, "philox_blocks")
        })?;
        Ok(PhiloxKernel {
            gpu: gpu.clone(),
            pipeline,
        })
    }

    /// The block and f32 uniform of each job.
    pub fn blocks(&self, jobs: &[PhiloxJob]) -> Result<Vec<PhiloxResult>, GpuError> {
        let per_dispatch =
            self.gpu.limits.max_compute_workgroups_per_dimension as usize * WORKGROUP_SIZE as usize;
        let mut out = Vec::with_capacity(jobs.len());
        for chunk in jobs.chunks(per_dispatch) {
            out.extend(self.dispatch(chunk)?);
        }
        Ok(out)
    }

    fn dispatch(&self, jobs: &[PhiloxJob]) -> Result<Vec<PhiloxResult>, GpuError> {
        let gpu = &self.gpu;
        let size = (jobs.len() * size_of::<PhiloxResult>()) as u64;
        let staging = gpu.scoped("philox", || {
            let jobs_buf = storage(gpu, "jobs", bytemuck::cast_slice(jobs));
            let out = buffer(
                gpu,
                "results",
                size,
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            );
            let staging = staging(gpu, size);
            let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("philox"),
                layout: &self.pipeline.get_bind_group_layout(0),
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: jobs_buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: out.as_entire_binding(),
                    },
                ],
            });
            let mut enc = gpu
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
            {
                let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("philox"),
                    timestamp_writes: None,
                });
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &bind, &[]);
                pass.dispatch_workgroups(workgroups(jobs.len()), 1, 1);
            }
            enc.copy_buffer_to_buffer(&out, 0, &staging, 0, size);
            gpu.queue.submit([enc.finish()]);
            staging
        })?;
        gpu.read(&staging)
    }
}
