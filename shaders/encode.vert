#version 460
// The encode pass's vertex stage: one triangle that covers the target (vertices at (-1,-1), (3,-1), (-1,3)).
void main() {
    vec2 corner = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
