/** The Jolt build's name and version, as engine ids spell them (vendor/jolt/build.json says how it was made). */

/** What an engine id names: the vendored build is no npm package. */
export const JOLT_PACKAGE = 'jolt-physics-simd-det';
/** JoltPhysics.js and Jolt versions and the compiler that made the build. */
export const JOLT_VERSION = '1.0.1+jolt-5.5.0+emcc-3.1.6';
