// SPDX-License-Identifier: MIT
// OpenGL drawing into an OSMesa context (Mesa's llvmpipe: GL 4.5 compatibility profile, at most
// 4 multisample samples on Debian 12). Anti-aliasing by edge coverage (a one-pixel alpha ramp
// across every edge, drawn at the frame's size), by supersampling (draw larger, average on the
// CPU) or by a multisample framebuffer; docs/rendering.md compares them. Geometry is built on the CPU as one triangle
// list in pixel coordinates and drawn with client vertex arrays: one draw call and one glReadPixels per frame.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <string>
#include <vector>

#include "bristle/render/render.h"
#include "layout.h"

namespace bristle::render {
namespace {

struct Vertex {
  float x;
  float y;
  std::uint8_t rgba[4];
};

/// One OSMesa context per thread, with framebuffers kept for the last frame size.
class ThreadContext {
 public:
  ThreadContext() {
    const int attributes[] = {OSMESA_FORMAT,       OSMESA_RGBA,          OSMESA_DEPTH_BITS, 0,
                              OSMESA_STENCIL_BITS, 0,                    OSMESA_PROFILE,    OSMESA_COMPAT_PROFILE,
                              0};
    m_context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (m_context == nullptr) throw RenderError("OSMesa: could not create an off-screen GL context (is libosmesa6 installed?)");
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

/// One point of a cross-section profile: `offset` pixels outward from a contour, where coverage is `alpha` (0 .. 1).
struct ProfilePoint {
  double offset;
  double alpha;
};

/// Collects coloured triangles in pixel coordinates. With `feather` on, every edge gets a ramp of
/// coverage one pixel wide centred on it (alpha 1 inside, 0 outside: the coverage of a pixel-wide
/// box filter across a straight edge), so a frame drawn at its own size is anti-aliased without
/// drawing 4 times the pixels; with it off, shapes have hard edges (for supersampling or none).
class Mesh {
 public:
  /// Feathers edges over `pixel` units (one drawn pixel, in the mesh's coordinates); 0 = hard edges.
  void SetFeather(double pixel) { m_pixel = pixel; }

  /// Filled convex polygon (corners in order, either winding).
  void Polygon(std::initializer_list<Point> corners, Rgba color) {
    m_contour.assign(corners.begin(), corners.end());
    Miters();
    Fill(Inradius(), color);
  }
  /// Rectangular frame `width` pixels wide just outside the rectangle (x0, y0) .. (x1, y1).
  void Frame(double x0, double y0, double x1, double y1, double width, Rgba color) {
    const double h = width / 2.0;
    m_contour = {{x0 - h, y0 - h}, {x1 + h, y0 - h}, {x1 + h, y1 + h}, {x0 - h, y1 + h}};
    Miters();
    Band(width, true, color);
  }
  /// Ring between radii `inner` and `outer` around (cx, cy) (pixels); inner 0 gives a disc.
  void Annulus(double cx, double cy, double inner, double outer, Rgba color) {
    if (outer <= 0.0 || outer <= inner) return;
    // Enough segments that a chord strays at most 0.1 pixels from the circle (pi / acos(1 - 0.1 / r)
    // is about pi * sqrt(5 r)): below what coverage can show, and for large circles far fewer thin
    // triangles for llvmpipe to set up than one segment per 2 pixels of circumference.
    const int segments = std::clamp(static_cast<int>(std::ceil(std::numbers::pi * std::sqrt(5.0 * outer))), 12, 1024);
    const double middle = inner <= 0.0 ? outer : (inner + outer) / 2.0;
    m_contour.resize(static_cast<std::size_t>(segments));
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / segments;
      m_contour[static_cast<std::size_t>(i)] = {cx + middle * std::cos(a), cy + middle * std::sin(a)};
    }
    Miters();
    if (inner > 0.0) {
      Band(outer - inner, true, color);
    } else {
      Fill(outer, color);
    }
  }
  /// Segment from a to b, `width` pixels wide (its ends are square and not feathered, so chained
  /// segments join without seams).
  void Segment(Point a, Point b, double width, Rgba color) {
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double length = std::hypot(dx, dy);
    if (length <= 1e-9) return;
    m_contour = {a, b};
    const Point normal{-dy / length, dx / length};
    m_miters = {normal, normal};
    Band(width, false, color);
  }
  const std::vector<Vertex>& Vertices() const { return m_vertices; }
  void Clear() { m_vertices.clear(); }

 private:
  void Add(Point p, Rgba c, double alpha) {
    m_vertices.push_back({static_cast<float>(p.x),
                          static_cast<float>(p.y),
                          {c.r, c.g, c.b, static_cast<std::uint8_t>(std::lround(c.a * alpha))}});
  }
  Point At(std::size_t i, double offset) const {
    return {m_contour[i].x + offset * m_miters[i].x, m_contour[i].y + offset * m_miters[i].y};
  }

  /// For each corner of the closed contour, the offset that moves both adjacent edges one pixel outward.
  void Miters() {
    const std::size_t n = m_contour.size();
    double area = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Point& p = m_contour[i];
      const Point& q = m_contour[(i + 1) % n];
      area += p.x * q.y - q.x * p.y;
    }
    const double outward = area >= 0.0 ? 1.0 : -1.0;
    m_normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Point& p = m_contour[i];
      const Point& q = m_contour[(i + 1) % n];
      const double length = std::max(std::hypot(q.x - p.x, q.y - p.y), 1e-12);
      m_normals[i] = {outward * (q.y - p.y) / length, -outward * (q.x - p.x) / length};
    }
    m_miters.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Point& before = m_normals[(i + n - 1) % n];
      const Point& after = m_normals[i];
      // (n1 + n2) / (1 + n1.n2) lies one unit from both edge lines; sharp corners are capped at 4.
      const double denominator = std::max(1.0 + before.x * after.x + before.y * after.y, 0.125);
      m_miters[i] = {(before.x + after.x) / denominator, (before.y + after.y) / denominator};
    }
  }
  /// Distance from the centroid to the nearest edge line: a tiny shape must not be inset past it.
  double Inradius() const {
    Point centre{0.0, 0.0};
    for (const Point& p : m_contour) centre = {centre.x + p.x, centre.y + p.y};
    const double n = static_cast<double>(m_contour.size());
    centre = {centre.x / n, centre.y / n};
    double nearest = 1e30;
    for (std::size_t i = 0; i < m_contour.size(); ++i) {
      const double distance =
          (m_contour[i].x - centre.x) * m_normals[i].x + (m_contour[i].y - centre.y) * m_normals[i].y;
      nearest = std::min(nearest, std::abs(distance));
    }
    return nearest;
  }
  /// The convex contour filled, its edge ramped when feathered: inset by half a pixel where the
  /// shape is wide enough (`inradius`, pixels), so a tiny shape keeps its middle solid.
  void Fill(double inradius, Rgba color) {
    if (!Feathers(color)) {
      Fan(0.0, color);
      return;
    }
    const double inset = std::min(0.5 * m_pixel, 0.8 * inradius);
    Fan(-inset, color);
    const ProfilePoint ramp[] = {{-inset, 1.0}, {0.5 * m_pixel, 0.0}};
    Strips(ramp, true, color);
  }
  /// Triangle fan over the contour moved `offset` pixels outward (a convex fill).
  void Fan(double offset, Rgba color) {
    for (std::size_t i = 1; i + 1 < m_contour.size(); ++i) {
      Add(At(0, offset), color, 1.0);
      Add(At(i, offset), color, 1.0);
      Add(At(i + 1, offset), color, 1.0);
    }
  }
  /// A band `width` pixels wide centred on the contour.
  void Band(double width, bool closed, Rgba color) {
    const double h = width / 2.0;
    const double p = 0.5 * m_pixel;
    if (!Feathers(color)) {
      const ProfilePoint hard[] = {{-h, 1.0}, {h, 1.0}};
      Strips(hard, closed, color);
    } else if (width >= m_pixel) {
      const ProfilePoint soft[] = {{-h - p, 0.0}, {-h + p, 1.0}, {h - p, 1.0}, {h + p, 0.0}};
      Strips(soft, closed, color);
    } else {
      // Thinner than a pixel: the box filter's trapezoid peaks at the width's share of a pixel.
      const double share = width / m_pixel;
      const ProfilePoint thin[] = {{-h - p, 0.0}, {h - p, share}, {p - h, share}, {h + p, 0.0}};
      Strips(thin, closed, color);
    }
  }
  /// Quads between consecutive profile offsets along every contour edge, alpha from the profile.
  template <std::size_t N>
  void Strips(const ProfilePoint (&profile)[N], bool closed, Rgba color) {
    const std::size_t n = m_contour.size();
    const std::size_t edges = closed ? n : n - 1;
    for (std::size_t k = 0; k + 1 < N; ++k) {
      const ProfilePoint& from = profile[k];
      const ProfilePoint& to = profile[k + 1];
      if (to.offset - from.offset <= 1e-9) continue;
      for (std::size_t i = 0; i < edges; ++i) {
        const std::size_t j = (i + 1) % n;
        const Point a = At(i, from.offset);
        const Point b = At(j, from.offset);
        const Point c = At(j, to.offset);
        const Point d = At(i, to.offset);
        Add(a, color, from.alpha);
        Add(b, color, from.alpha);
        Add(c, color, to.alpha);
        Add(a, color, from.alpha);
        Add(c, color, to.alpha);
        Add(d, color, to.alpha);
      }
    }
  }

  /// Whether edges of `color` get a ramp. A colour at most 48/255 opaque (the target band) steps
  // by under a fifth of the contrast at its edge, where stair-steps do not show; its ramps were
  // a sixth of the paper frame's drawing time (llvmpipe pays per thin triangle and tile).
  bool Feathers(Rgba color) const { return m_pixel > 0.0 && color.a > 48; }

  double m_pixel = 0.0;  // one drawn pixel in mesh units; 0 = hard edges
  std::vector<Point> m_contour;
  std::vector<Point> m_normals;
  std::vector<Point> m_miters;
  std::vector<Vertex> m_vertices;
};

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
      const std::uint8_t* row = big.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(factor) + static_cast<std::size_t>(k)) * bigRow;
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

Rgba WithAlpha(Rgba color, double factor) {
  color.a = static_cast<std::uint8_t>(std::clamp(color.a * factor, 0.0, 255.0));
  return color;
}

/// The whole scene except text, in drawing order (later covers earlier).
void BuildMesh(const Scene& scene, const FrameStyle& style, const detail::Layout& layout, Mesh& mesh) {
  const Palette& palette = style.palette;
  const double s = layout.scale;

  // Target circles and bands first: they are context and must never hide a robot.
  for (const SceneBeacon& beacon : scene.beacons) {
    if (beacon.ring_radius <= 0.0) continue;
    const Point c = layout.ToPixel(beacon.x, beacon.y);
    const double r = beacon.ring_radius * s;
    if (beacon.ring_band > 0.0) {
      const double half = beacon.ring_band * s / 2.0;
      mesh.Annulus(c.x, c.y, std::max(0.0, r - half), r + half, palette.band);
    }
    const double line = std::max(1.0, 0.004 * layout.side);
    mesh.Annulus(c.x, c.y, r - line / 2.0, r + line / 2.0, palette.ring);
  }

  // Walls sit just outside the room so the whole floor stays visible.
  const double x0 = layout.originX;
  const double y0 = layout.originY;
  const double x1 = x0 + layout.side;
  const double y1 = y0 + layout.side;
  const double w = layout.wall;
  // One frame rather than four rectangles, so feathered edges leave no seam at the corners.
  mesh.Frame(x0, y0, x1, y1, w, palette.wall);

  const double radius = scene.robot_diameter / 2.0 * s;

  // Trails fade from transparent (oldest) to the trail colour (newest).
  const double trailWidth = std::max(1.0, 0.18 * radius);
  for (const auto& trail : scene.trails) {
    const std::size_t n = trail.size();
    for (std::size_t k = 1; k < n; ++k) {
      const double age = static_cast<double>(k) / static_cast<double>(n);
      mesh.Segment(layout.ToPixel(trail[k - 1].x, trail[k - 1].y), layout.ToPixel(trail[k].x, trail[k].y), trailWidth,
                   WithAlpha(palette.trail, 0.15 + 0.85 * age));
    }
  }

  // Beacons: a small diamond, about as wide as a robot.
  for (const SceneBeacon& beacon : scene.beacons) {
    const Point c = layout.ToPixel(beacon.x, beacon.y);
    const double h = std::max(4.0, radius * 0.8);
    mesh.Polygon({{c.x, c.y - h}, {c.x + h, c.y}, {c.x, c.y + h}, {c.x - h, c.y}}, palette.beacon);
  }

  // Robots: a faint outline of the body and a filled arrow inside it along the heading.
  // Arrow in units of the radius, x forward: tip 0.92, head from 0.10 (half width 0.62), shaft half width 0.2 back to -0.8.
  const double outline = std::max(1.0, 0.08 * radius);
  for (const SceneRobot& robot : scene.robots) {
    const Point c = layout.ToPixel(robot.x, robot.y);
    const Rgba color = palette.For(robot.status);
    mesh.Annulus(c.x, c.y, radius - outline, radius, WithAlpha(color, 0.35));
    // Image y grows downwards, so a counterclockwise room heading has a negative pixel y component.
    const double fx = std::cos(robot.heading) * radius;
    const double fy = -std::sin(robot.heading) * radius;
    const double lx = -fy;
    const double ly = fx;
    auto at = [&](double forward, double left) { return Point{c.x + fx * forward + lx * left, c.y + fy * forward + ly * left}; };
    mesh.Polygon({at(0.92, 0.0), at(0.10, 0.62), at(0.10, -0.62)}, color);
    // The shaft runs well into the head (to 0.4, where the head is 0.39 wide) so that its feathered
    // front edge lies under the head's solid middle; ending it at the head's base would leave two
    // half-covered ramps on one line, a visible seam across the arrow.
    mesh.Polygon({at(0.4, 0.2), at(-0.8, 0.2), at(-0.8, -0.2), at(0.4, -0.2)}, color);
  }

  // Contact rings last, over the robots they mark: a ring of half a body radius (at least 4 pixels).
  if (style.contact_rings) {
    const double outer = std::max(4.0, 0.5 * radius);
    const double line = std::max(1.5, 0.15 * radius);
    for (const Point& contact : scene.contacts) {
      const Point c = layout.ToPixel(contact.x, contact.y);
      mesh.Annulus(c.x, c.y, outer - line, outer, style.contact_ring);
    }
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
  BuildMesh(scene, style, layout, mesh);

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
  if (samples > 1) glEnable(GL_MULTISAMPLE);
  else glDisable(GL_MULTISAMPLE);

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
