// Which band a horizontal position (0..1) is in, as a colour.
#import "palette.wgsl"

fn band(x: f32) -> vec4f {
    return select(RIGHT, LEFT, x < 0.5);
}
