// Twin of src/gpu/philox.rs (`PhiloxKernel::blocks`): Philox blocks and f32
// uniforms at given counters, the GPU side of the cross-backend stream
// tests (tests/suite/gpu.rs), built on rng.wgsl.

struct PhiloxJob {
    counter: vec4<u32>,
    key: vec2<u32>,
    // Pads the struct to its 16-byte alignment.
    pad: vec2<u32>,
}

struct PhiloxResult {
    block: vec4<u32>,
    uniform: f32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

@group(0) @binding(0) var<storage, read> jobs: array<PhiloxJob>;
@group(0) @binding(1) var<storage, read_write> results: array<PhiloxResult>;

@compute @workgroup_size(64)
fn philox_blocks(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= arrayLength(&jobs) {
        return;
    }
    let j = jobs[i];
    let block = philox4x32_10(j.counter, j.key);
    results[i] = PhiloxResult(block, u32_to_unit_f32(block.x), 0u, 0u, 0u);
}
