// gl_harness.cpp: see gl_harness.hpp. The camera, the object matrices and the eye-space
// lights come from clshade's own frame setup, so both renderers draw the same thing.
#define GL_GLEXT_PROTOTYPES
#include "gl_harness.hpp"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <stdexcept>

#include "scene_buffers.hpp"

namespace bench {
namespace {

// The lighting equation of docs/scene-format.md in GLSL 1.20, eye space.
const char* kLighting = R"(
uniform int u_nlights;
uniform vec4 u_lpos[MAXL], u_la[MAXL], u_ld[MAXL], u_ls[MAXL], u_sdir[MAXL];
uniform vec4 u_latt[MAXL];  // k0, k1, k2, is_spot
uniform vec2 u_lspot[MAXL]; // cos(cutoff), exponent
uniform vec3 u_me, u_ma, u_md, u_ms, u_global;
uniform float u_shin, u_alpha;
uniform bool u_local;
float powr0(float x, float y) { return y == 0.0 ? 1.0 : (x <= 0.0 ? 0.0 : exp2(y * log2(x))); }
vec4 light(vec3 p, vec3 n) {
    vec3 c = u_me + u_ma * u_global;
    vec3 V = u_local ? normalize(-p) : vec3(0.0, 0.0, 1.0);
    for (int i = 0; i < MAXL; ++i) {
        if (i >= u_nlights) break;
        vec3 L; float att = 1.0;
        if (u_lpos[i].w == 0.0) { L = normalize(u_lpos[i].xyz); }
        else {
            vec3 v = u_lpos[i].xyz / u_lpos[i].w - p;
            float d = length(v);
            L = v / d;
            att = 1.0 / (u_latt[i].x + u_latt[i].y * d + u_latt[i].z * d * d);
        }
        if (u_latt[i].w != 0.0) {
            float cs = dot(-L, u_sdir[i].xyz);
            att *= cs >= u_lspot[i].x ? powr0(max(cs, 0.0), u_lspot[i].y) : 0.0;
        }
        float ndotl = dot(n, L);
        vec3 term = u_ma * u_la[i].rgb + max(ndotl, 0.0) * u_md * u_ld[i].rgb;
        if (ndotl > 0.0) term += powr0(max(dot(n, normalize(L + V)), 0.0), u_shin) * u_ms * u_ls[i].rgb;
        c += att * term;
    }
    return vec4(clamp(c, 0.0, 1.0), u_alpha);
}
)";

const char* kPhongVS = R"(
varying vec3 v_p; varying vec3 v_n;
void main() { v_p = vec3(gl_ModelViewMatrix * gl_Vertex); v_n = gl_NormalMatrix * gl_Normal; gl_Position = ftransform(); }
)";
const char* kPhongFS = R"(
varying vec3 v_p; varying vec3 v_n;
void main() { gl_FragColor = light(v_p, normalize(v_n)); }
)";
// Flat: every vertex of a triangle carries the triangle's centroid (texcoord 0) and
// face normal, so the three vertex colours are equal.
const char* kFlatVS = R"(
void main() {
    vec3 p = vec3(gl_ModelViewMatrix * vec4(gl_MultiTexCoord0.xyz, 1.0));
    gl_FrontColor = light(p, normalize(gl_NormalMatrix * gl_Normal));
    gl_Position = ftransform();
}
)";
const char* kFlatFS = "void main() { gl_FragColor = gl_Color; }\n";

GLuint compile(GLenum type, const std::string& src) {
    GLuint s = glCreateShader(type);
    const char* p = src.c_str();
    glShaderSource(s, 1, &p, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("GLSL compile failed: ") + log);
    }
    return s;
}

GLuint program(const std::string& header, const char* vs, const char* prepared, bool lighting_in_vs) {
    GLuint p = glCreateProgram();
    glAttachShader(p, compile(GL_VERTEX_SHADER, header + (lighting_in_vs ? kLighting : "") + vs));
    glAttachShader(p, compile(GL_FRAGMENT_SHADER, header + (lighting_in_vs ? "" : kLighting) + prepared));
    glLinkProgram(p);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) throw std::runtime_error("GLSL link failed");
    return p;
}

struct Buffers {
    GLuint pos = 0, normal = 0, index = 0;  // indexed: phong and gouraud
    GLsizei count = 0;
    GLuint flat_pos = 0, flat_normal = 0, flat_centroid = 0;  // one vertex per corner
    GLsizei flat_count = 0;
};

template <typename T>
GLuint buffer(GLenum target, const std::vector<T>& data) {
    GLuint b;
    glGenBuffers(1, &b);
    glBindBuffer(target, b);
    glBufferData(target, GLsizeiptr(data.size() * sizeof(T)), data.data(), GL_STATIC_DRAW);
    return b;
}

}  // namespace

struct GlHarness::Impl {
    OSMesaContext ctx = nullptr;
    std::vector<unsigned char> buffer;
    int width = 0, height = 0;
    clshade::Scene scene;
    clshade::PreparedView frame;
    std::vector<Buffers> meshes;
    GLuint phong = 0, flat = 0;
    GLuint fbo = 0, colour_rb = 0, depth_rb = 0;  // multisampled: the framebuffer drawn into

    // A multisampled framebuffer of `samples` samples (0: none, draw into OSMesa's).
    void multisample(int samples) {
        if (fbo) {
            glDeleteFramebuffers(1, &fbo);
            glDeleteRenderbuffers(1, &colour_rb);
            glDeleteRenderbuffers(1, &depth_rb);
            fbo = colour_rb = depth_rb = 0;
        }
        if (samples <= 1) return;
        glGenRenderbuffers(1, &colour_rb);
        glBindRenderbuffer(GL_RENDERBUFFER, colour_rb);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
        glGenRenderbuffers(1, &depth_rb);
        glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
        GLint got = 0;
        glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE || got != samples) {
            throw std::runtime_error("no " + std::to_string(samples) + "-sample framebuffer (got " +
                                     std::to_string(got) + ")");
        }
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }

    void set_uniforms(GLuint p, const clshade::Scene& s, size_t object) {
        glUseProgram(p);
        auto loc = [&](const char* n) { return glGetUniformLocation(p, n); };
        int n = int(frame.lights.size());
        std::vector<float> pos, la, ld, ls, sdir, att, spot;
        for (const ClsLight& l : frame.lights) {
            for (float v : {l.position.x, l.position.y, l.position.z, l.position.w}) pos.push_back(v);
            for (float v : {l.ambient.x, l.ambient.y, l.ambient.z, 1.0f}) la.push_back(v);
            for (float v : {l.diffuse.x, l.diffuse.y, l.diffuse.z, 1.0f}) ld.push_back(v);
            for (float v : {l.specular.x, l.specular.y, l.specular.z, 1.0f}) ls.push_back(v);
            for (float v : {l.spot_direction.x, l.spot_direction.y, l.spot_direction.z, 0.0f}) sdir.push_back(v);
            for (float v : {l.k0, l.k1, l.k2, float(l.is_spot)}) att.push_back(v);
            spot.push_back(l.spot_cos_cutoff);
            spot.push_back(l.spot_exponent);
        }
        glUniform1i(loc("u_nlights"), n);
        if (n) {
            glUniform4fv(loc("u_lpos"), n, pos.data());
            glUniform4fv(loc("u_la"), n, la.data());
            glUniform4fv(loc("u_ld"), n, ld.data());
            glUniform4fv(loc("u_ls"), n, ls.data());
            glUniform4fv(loc("u_sdir"), n, sdir.data());
            glUniform4fv(loc("u_latt"), n, att.data());
            glUniform2fv(loc("u_lspot"), n, spot.data());
        }
        const clshade::Material& m = s.objects[object].material;
        glUniform3fv(loc("u_me"), 1, &m.emission.x);
        glUniform3fv(loc("u_ma"), 1, &m.ambient.x);
        glUniform3fv(loc("u_md"), 1, &m.diffuse.x);
        glUniform3fv(loc("u_ms"), 1, &m.specular.x);
        glUniform3fv(loc("u_global"), 1, &s.light_model.ambient.x);
        glUniform1f(loc("u_shin"), m.shininess);
        glUniform1f(loc("u_alpha"), m.diffuse.a);
        glUniform1i(loc("u_local"), s.light_model.local_viewer);
    }

    void set_fixed_function() {
        glUseProgram(0);
        glEnable(GL_LIGHTING);
        glEnable(GL_NORMALIZE);
        glShadeModel(GL_SMOOTH);
        glLightModelfv(GL_LIGHT_MODEL_AMBIENT, &scene.light_model.ambient.x);
        glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, scene.light_model.local_viewer);
        glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, scene.light_model.two_side);
        // Lights are already in eye space: set them under an identity modelview.
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity();
        for (int i = 0; i < 8; ++i) glDisable(GL_LIGHT0 + i);
        for (size_t i = 0; i < frame.lights.size() && i < 8; ++i) {
            const ClsLight& l = frame.lights[i];
            GLenum id = GLenum(GL_LIGHT0 + i);
            glEnable(id);
            glLightfv(id, GL_POSITION, &l.position.x);
            glLightfv(id, GL_AMBIENT, &l.ambient.x);
            glLightfv(id, GL_DIFFUSE, &l.diffuse.x);
            glLightfv(id, GL_SPECULAR, &l.specular.x);
            glLightfv(id, GL_SPOT_DIRECTION, &l.spot_direction.x);
            const clshade::Light& src = scene.lights[i];
            glLightf(id, GL_SPOT_CUTOFF, src.spot_cutoff);
            glLightf(id, GL_SPOT_EXPONENT, src.spot_exponent);
            glLightf(id, GL_CONSTANT_ATTENUATION, l.k0);
            glLightf(id, GL_LINEAR_ATTENUATION, l.k1);
            glLightf(id, GL_QUADRATIC_ATTENUATION, l.k2);
        }
    }
};

GlHarness::GlHarness() : impl_(new Impl) {}

GlHarness::~GlHarness() {
    if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

std::string GlHarness::renderer() const {
    const GLubyte* r = glGetString(GL_RENDERER);
    return r ? reinterpret_cast<const char*>(r) : "?";
}

void GlHarness::upload(const clshade::Scene& s) {
    Impl& m = *impl_;
    if (!m.ctx || m.width != s.image.width || m.height != s.image.height) {
        if (m.ctx) OSMesaDestroyContext(m.ctx);
        m.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
        if (!m.ctx) throw std::runtime_error("OSMesaCreateContextExt failed");
        m.width = s.image.width;
        m.height = s.image.height;
        m.buffer.assign(size_t(m.width) * m.height * 4, 0);
        if (!OSMesaMakeCurrent(m.ctx, m.buffer.data(), GL_UNSIGNED_BYTE, m.width, m.height)) {
            throw std::runtime_error("OSMesaMakeCurrent failed (image too large for OSMesa?)");
        }
    }
    m.scene = s;
    m.multisample(s.image.samples);
    clshade::SceneBuffers flat = clshade::flatten_scene(s);
    m.frame = clshade::prepare_view(s, s.camera, flat);
    std::string header = "#version 120\n#define MAXL " + std::to_string(std::max<size_t>(1, s.lights.size())) + "\n";
    m.phong = program(header, kPhongVS, kPhongFS, false);
    m.flat = program(header, kFlatVS, kFlatFS, true);
    m.meshes.clear();
    for (const clshade::Object& o : s.objects) {
        const clshade::Mesh& mesh = *o.mesh;
        Buffers b;
        b.pos = buffer(GL_ARRAY_BUFFER, mesh.positions);
        b.normal = buffer(GL_ARRAY_BUFFER, mesh.normals);
        b.index = buffer(GL_ELEMENT_ARRAY_BUFFER, mesh.triangles);
        b.count = GLsizei(mesh.triangles.size() * 3);
        std::vector<glm::vec3> fp, fn, fc;
        for (const glm::uvec3& t : mesh.triangles) {
            glm::vec3 a = mesh.positions[t.x], bb = mesh.positions[t.y], c = mesh.positions[t.z];
            glm::vec3 n = glm::cross(bb - a, c - a);
            float len = glm::length(n);
            n = len > 0.0f ? n / len : n;
            for (const glm::vec3& p : {a, bb, c}) {
                fp.push_back(p);
                fn.push_back(n);
                fc.push_back((a + bb + c) / 3.0f);
            }
        }
        b.flat_pos = buffer(GL_ARRAY_BUFFER, fp);
        b.flat_normal = buffer(GL_ARRAY_BUFFER, fn);
        b.flat_centroid = buffer(GL_ARRAY_BUFFER, fc);
        b.flat_count = GLsizei(fp.size());
        m.meshes.push_back(b);
    }
    glFinish();
}

void GlHarness::render(clshade::Shading mode) {
    Impl& m = *impl_;
    const clshade::Scene& s = m.scene;
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
    glViewport(0, 0, m.width, m.height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glClearColor(s.image.background.r, s.image.background.g, s.image.background.b, s.image.background.a);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glm::mat4 proj(m.frame.clip_from_eye);
    glLoadMatrixf(&proj[0][0]);
    if (mode == clshade::Shading::Gouraud)
        m.set_fixed_function();
    else
        glDisable(GL_LIGHTING);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    for (size_t o = 0; o < m.meshes.size(); ++o) {
        const Buffers& b = m.meshes[o];
        glMatrixMode(GL_MODELVIEW);
        glLoadMatrixf(&m.frame.objects[o].eye_from_object[0].x);
        if (mode == clshade::Shading::Gouraud) {
            const clshade::Material& mat = s.objects[o].material;
            glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, &mat.emission.x);
            glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, &mat.ambient.x);
            glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, &mat.diffuse.x);
            glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, &mat.specular.x);
            glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, mat.shininess);
        } else {
            m.set_uniforms(mode == clshade::Shading::Phong ? m.phong : m.flat, s, o);
        }
        if (mode == clshade::Shading::Flat) {
            glBindBuffer(GL_ARRAY_BUFFER, b.flat_pos);
            glVertexPointer(3, GL_FLOAT, 0, nullptr);
            glBindBuffer(GL_ARRAY_BUFFER, b.flat_normal);
            glNormalPointer(GL_FLOAT, 0, nullptr);
            glEnableClientState(GL_TEXTURE_COORD_ARRAY);
            glBindBuffer(GL_ARRAY_BUFFER, b.flat_centroid);
            glTexCoordPointer(3, GL_FLOAT, 0, nullptr);
            glDrawArrays(GL_TRIANGLES, 0, b.flat_count);
            glDisableClientState(GL_TEXTURE_COORD_ARRAY);
        } else {
            glBindBuffer(GL_ARRAY_BUFFER, b.pos);
            glVertexPointer(3, GL_FLOAT, 0, nullptr);
            glBindBuffer(GL_ARRAY_BUFFER, b.normal);
            glNormalPointer(GL_FLOAT, 0, nullptr);
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.index);
            glDrawElements(GL_TRIANGLES, b.count, GL_UNSIGNED_INT, nullptr);
        }
    }
    if (m.fbo) {
        // Resolve the samples into OSMesa's buffer (the mean, as clshade's resolve).
        glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glBlitFramebuffer(0, 0, m.width, m.height, 0, 0, m.width, m.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    glFinish();
}

std::vector<unsigned char> GlHarness::pixels() const {
    // OSMesa's buffer has row 0 at the bottom; flip it.
    const Impl& m = *impl_;
    std::vector<unsigned char> out(m.buffer.size());
    size_t row = size_t(m.width) * 4;
    for (int y = 0; y < m.height; ++y)
        std::copy_n(&m.buffer[size_t(m.height - 1 - y) * row], row, &out[size_t(y) * row]);
    return out;
}

}  // namespace bench
