// Imports the shader that imports it.
#import "../import_cycle.wgsl"
