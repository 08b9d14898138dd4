#version 460
// The benchmark's floor: the forward pass's geometry with a constant colour, i.e. what rasterisation costs
// without shading.
layout(location = 0) out vec4 o_color;

void main() {
    o_color = vec4(0.5, 0.5, 0.5, 1.0);
}
