// SPDX-License-Identifier: MIT
// OpenGL drawing into an OSMesa context (Mesa's llvmpipe: GL 4.5 compatibility profile, at most
// 4 multisample samples on Debian 12). Anti-aliasing by edge coverage (a one-pixel alpha ramp
// across every edge, drawn at the frame's size), by supersampling (draw larger, average on the
// CPU) or by a multisample framebuffer; docs/rendering.md compares them. Geometry is built on the CPU as one triangle
// list in pixel coordinates (mesh.cpp) and drawn with client vertex arrays: one draw call and one glReadPixels per
// frame.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <string>
#include <vector>

#include "bristle/render/mesh.h"
#include "bristle/render/render.h"
#include "layout.h"

namespace bristle::render {
namespace {

/// One OSMesa context per thread, with framebuffers kept for the last frame size.
class ThreadContext {
 public:
  ThreadContext() {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_COMPAT_PROFILE,
                              0};
    m_context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (m_context == nullptr)
      throw RenderError("OSMesa: could not create an off-screen GL context (is libosmesa6 installed?)");
    MakeCurrent();
    glGetIntegerv(GL_MAX_SAMPLES, &m_maxSamples);
    m_maxSamples = std::max(m_maxSamples, 1);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &m_maxSize);
  }
  ~ThreadContext() {
    if (m_context == nullptr) return;
    MakeCurrent();
    Release();
    OSMesaDestroyContext(m_context);
  }
  ThreadContext(const ThreadContext&) = delete;
  ThreadContext& operator=(const ThreadContext&) = delete;

  void MakeCurrent() {
    // OSMesa needs a buffer to bind; drawing goes to framebuffer objects, so a tiny one will do.
    if (!OSMesaMakeCurrent(m_context, m_dummy, GL_UNSIGNED_BYTE, 1, 1))
      throw RenderError("OSMesa: could not make the GL context current");
  }

  /// Multisample samples for a request (llvmpipe caps them at GL_MAX_SAMPLES = 4).
  int Samples(int requested) const { return std::clamp(requested, 1, m_maxSamples); }

  /// Supersampling factor per side for a request of `requested` samples per pixel at this size.
  int Factor(int requested, int width, int height) const {
    int factor = std::clamp(static_cast<int>(std::lround(std::sqrt(static_cast<double>(requested)))), 1, 4);
    while (factor > 1 && (factor * width > m_maxSize || factor * height > m_maxSize)) --factor;
    return factor;
  }

  /// Binds framebuffers for a width x height frame with `samples` samples; returns the FBO to draw into.
  GLuint Prepare(int width, int height, int samples) {
    if (width != m_width || height != m_height || samples != m_samples) {
      Release();
      glGenFramebuffers(1, &m_resolveFbo);
      glGenRenderbuffers(1, &m_resolveRb);
      glBindRenderbuffer(GL_RENDERBUFFER, m_resolveRb);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
      glBindFramebuffer(GL_FRAMEBUFFER, m_resolveFbo);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m_resolveRb);
      Check("resolve");
      if (samples > 1) {
        glGenFramebuffers(1, &m_msFbo);
        glGenRenderbuffers(1, &m_msRb);
        glBindRenderbuffer(GL_RENDERBUFFER, m_msRb);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
        glBindFramebuffer(GL_FRAMEBUFFER, m_msFbo);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m_msRb);
        Check("multisample");
      }
      m_width = width;
      m_height = height;
      m_samples = samples;
    }
    const GLuint target = m_samples > 1 ? m_msFbo : m_resolveFbo;
    glBindFramebuffer(GL_FRAMEBUFFER, target);
    return target;
  }

  /// Resolves the multisample buffer (if any) and reads the frame once into `out` (width*height*4 bytes).
  void Read(std::uint8_t* out) {
    if (m_samples > 1) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, m_msFbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m_resolveFbo);
      glBlitFramebuffer(0, 0, m_width, m_height, 0, 0, m_width, m_height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m_resolveFbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, m_width, m_height, GL_RGBA, GL_UNSIGNED_BYTE, out);
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) throw RenderError("OpenGL error " + std::to_string(error) + " while reading the frame");
  }

 private:
  void Check(const char* which) {
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError(std::string("OpenGL: incomplete ") + which + " framebuffer (status " + std::to_string(status) +
                        ") at " + std::to_string(m_width) + "x" + std::to_string(m_height));
  }
  void Release() {
    if (m_msFbo != 0) glDeleteFramebuffers(1, &m_msFbo);
    if (m_msRb != 0) glDeleteRenderbuffers(1, &m_msRb);
    if (m_resolveFbo != 0) glDeleteFramebuffers(1, &m_resolveFbo);
    if (m_resolveRb != 0) glDeleteRenderbuffers(1, &m_resolveRb);
    m_msFbo = m_msRb = m_resolveFbo = m_resolveRb = 0;
    m_width = m_height = m_samples = 0;
  }

  OSMesaContext m_context = nullptr;
  std::uint8_t m_dummy[4] = {0, 0, 0, 0};
  GLint m_maxSamples = 1;
  GLint m_maxSize = 4096;
  GLuint m_msFbo = 0;
  GLuint m_msRb = 0;
  GLuint m_resolveFbo = 0;
  GLuint m_resolveRb = 0;
  int m_width = 0;
  int m_height = 0;
  int m_samples = 0;
};

/// How a style's anti-aliasing is carried out in this context.
struct Sampling {
  int samples = 1;       // multisample samples per drawn pixel
  int factor = 1;        // supersampling factor per side
  bool feather = false;  // edges ramp over one drawn pixel
};

Sampling SamplingFor(const ThreadContext& context, const FrameStyle& style) {
  Sampling sampling;
  if (style.antialias <= 1) return sampling;
  switch (style.antialias_method) {
    case AntialiasMethod::Coverage:
      // 4 (the default) draws at the frame's own size; 9 and 16 add 3 x 3 or 4 x 4 supersampling.
      sampling.feather = true;
      if (style.antialias >= 9) sampling.factor = context.Factor(style.antialias, style.width, style.height);
      break;
    case AntialiasMethod::Supersample:
      sampling.factor = context.Factor(style.antialias, style.width, style.height);
      break;
    case AntialiasMethod::Multisample:
      sampling.samples = context.Samples(style.antialias);
      break;
  }
  return sampling;
}

ThreadContext& CurrentContext() {
  // llvmpipe's rasteriser threads allocate their bins for each frame and free them after it, and
  // glibc then hands the memory back to the kernel: every frame paid fresh page faults again (a
  // 1,000-robot crowd frame took 95 instead of 22 ms, depending on how the heap happened to lie).
  // Keeping up to 256 MiB of freed memory per arena for reuse makes the cost steady.
  static std::once_flag keepFreedMemory;
  std::call_once(keepFreedMemory, [] { mallopt(M_TRIM_THRESHOLD, 256 << 20); });
  thread_local ThreadContext context;
  context.MakeCurrent();
  return context;
}

/// Averages factor x factor blocks of `big` (rows of big_width pixels) into `out`.
void Downsample(const std::vector<std::uint8_t>& big, int factor, Image& out) {
  if (factor == 2) {
    // The default 2x2 case with constant strides, which the compiler vectorises.
    const std::size_t w = static_cast<std::size_t>(out.width);
    for (std::size_t y = 0; y < static_cast<std::size_t>(out.height); ++y) {
      const std::uint8_t* r0 = big.data() + 2 * y * w * 8;
      const std::uint8_t* r1 = r0 + w * 8;
      std::uint8_t* dst = out.pixels.data() + y * w * 4;
      for (std::size_t x = 0; x < w; ++x)
        for (std::size_t c = 0; c < 4; ++c)
          dst[4 * x + c] = static_cast<std::uint8_t>(
              (r0[8 * x + c] + r0[8 * x + 4 + c] + r1[8 * x + c] + r1[8 * x + 4 + c] + 2) >> 2);
    }
    return;
  }
  const std::size_t bigRow = static_cast<std::size_t>(out.width) * static_cast<std::size_t>(factor) * 4;
  const unsigned area = static_cast<unsigned>(factor * factor);
  std::vector<unsigned> sums(static_cast<std::size_t>(out.width) * 4);
  for (int y = 0; y < out.height; ++y) {
    std::fill(sums.begin(), sums.end(), 0u);
    for (int k = 0; k < factor; ++k) {
      const std::uint8_t* row =
          big.data() +
          (static_cast<std::size_t>(y) * static_cast<std::size_t>(factor) + static_cast<std::size_t>(k)) * bigRow;
      for (int x = 0; x < out.width; ++x) {
        unsigned* sum = &sums[static_cast<std::size_t>(x) * 4];
        const std::uint8_t* px = row + static_cast<std::size_t>(x) * static_cast<std::size_t>(factor) * 4;
        for (int j = 0; j < factor; ++j, px += 4) {
          sum[0] += px[0];
          sum[1] += px[1];
          sum[2] += px[2];
          sum[3] += px[3];
        }
      }
    }
    std::uint8_t* dst = out.pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width) * 4;
    for (std::size_t i = 0; i < sums.size(); ++i) dst[i] = static_cast<std::uint8_t>((sums[i] + area / 2) / area);
  }
}

}  // namespace

namespace detail {
void DrawSceneText(Image& image, const Scene& scene, const FrameStyle& style, const Layout& layout);
}  // namespace detail

Renderer::Renderer() = default;

Image Renderer::Render(const Scene& scene, const FrameStyle& style) {
  Image image;
  RenderInto(scene, style, image);
  return image;
}

void Renderer::RenderInto(const Scene& scene, const FrameStyle& style, Image& out) {
  Validate(style);
  ThreadContext& context = CurrentContext();
  const Sampling sampling = SamplingFor(context, style);
  const int samples = sampling.samples;
  const int factor = sampling.factor;
  const int drawWidth = style.width * factor;
  const int drawHeight = style.height * factor;
  context.Prepare(drawWidth, drawHeight, samples);

  const detail::Layout layout = detail::MakeLayout(scene, style);
  thread_local Mesh mesh;
  mesh.Clear();
  // The mesh is in output pixels, so one drawn pixel is 1 / factor of them.
  mesh.SetFeather(sampling.feather ? 1.0 / factor : 0.0);
  BuildSceneMesh(scene, style, mesh);

  // Geometry stays in output pixels; a larger viewport is all supersampling needs.
  glViewport(0, 0, drawWidth, drawHeight);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  // Pixel y grows downwards and maps straight to GL's row index, so glReadPixels (bottom row
  // first) hands back the image top row first: no flip needed after reading.
  glOrtho(0.0, style.width, 0.0, style.height, -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  // Colour blends by alpha; destination alpha stays opaque over an opaque background.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  if (samples > 1)
    glEnable(GL_MULTISAMPLE);
  else
    glDisable(GL_MULTISAMPLE);

  const Rgba bg = style.palette.background;
  glClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, bg.a / 255.0f);
  glClear(GL_COLOR_BUFFER_BIT);

  const auto& vertices = mesh.Vertices();
  if (!vertices.empty()) {
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(2, GL_FLOAT, sizeof(Vertex), &vertices[0].x);
    glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(Vertex), &vertices[0].rgba[0]);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size()));
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
  }

  out.width = style.width;
  out.height = style.height;
  out.pixels.resize(static_cast<std::size_t>(style.width) * static_cast<std::size_t>(style.height) * 4);
  if (factor == 1) {
    context.Read(out.pixels.data());
  } else {
    thread_local std::vector<std::uint8_t> big;
    big.resize(static_cast<std::size_t>(drawWidth) * static_cast<std::size_t>(drawHeight) * 4);
    context.Read(big.data());
    Downsample(big, factor, out);
  }

  detail::DrawSceneText(out, scene, style, layout);
}

std::string Renderer::GlInfo() {
  CurrentContext();
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(version != nullptr ? version : "?") + ", " + (renderer != nullptr ? renderer : "?");
}

int Renderer::EffectiveSamples(const FrameStyle& style) {
  const Sampling sampling = SamplingFor(CurrentContext(), style);
  return sampling.samples * sampling.factor * sampling.factor;
}

}  // namespace bristle::render
