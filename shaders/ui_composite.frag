#version 460
// The UI overlay's composite for what the side panel does not cover opaquely (labels, popups, the panel's
// edge): the UI, drawn into an image of the window's format whenever it changes (premultiplied colour over
// transparent black), laid over the views by premultiplied "over" blending (src + (1 - src.a) * dst), which
// gives what drawing its triangles onto the views gives ("over" is associative; the image holds 8 bits a
// channel, so a translucent pixel may land a code away). One texel a pixel, read where the pixel is (the image
// is the window's size).
layout(set = 0, binding = 0) uniform sampler2D ui_image;

layout(location = 0) out vec4 o_color;

void main() {
    o_color = texelFetch(ui_image, ivec2(gl_FragCoord.xy), 0);
}
