// Which varyings a module declares: the bits of VARYINGS, set by build.rs per module (src/model/shading/varyings.rs
// says which set a pipeline takes, and why: lavapipe sets up every declared fragment input of every triangle,
// read or not). Without VARYINGS (the uber shader) a module declares them all. An input a set leaves out reads
// as zero in the fragment stage; an output it leaves out is a private variable nothing reads. The uber shader
// (127) leaves out VARY_SCREEN_W and the vertex colours: only designed pipelines take those.
#ifndef VARYINGS_GLSL
#define VARYINGS_GLSL

#define VARY_SURFACE 1            // world position and normal
#define VARY_TANGENT 2            // tangent and handedness
#define VARY_UV 4                 // texture coordinates
#define VARY_LIT 8                // Gouraud's lit colour, interpolated
#define VARY_FLAT 16              // flat's lit colour, one per face
#define VARY_TANGENT_ATTRIBUTE 32 // vertex stage: the tangent attribute, for Schlick's model lit per vertex
#define VARY_SPLIT 64             // the lit colour in two parts, base and specular, for a texture to modulate
#define VARY_SCREEN_W 128         // screen space under MSAA: the clip w at Gouraud's centroid (forward.frag)
#define VARY_COLOUR 256           // the vertex colour, interpolated (Phong interpolation)
#define VARY_COLOUR_ATTRIBUTE 512 // vertex stage: the colour attribute, for coloured vertices lit per vertex

#ifndef VARYINGS
#define VARYINGS 127
#endif

#define DECLARES(bits) ((VARYINGS & (bits)) != 0)

#endif
