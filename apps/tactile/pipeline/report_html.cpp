#include "report_html.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/mesh_query.hpp"
#include "three_js.hpp"

namespace tactile::cli::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string escape(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string(), "cannot read a stage output for the report");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out += k <= n ? digits[(v >> (18 - 6 * k)) & 63] : '=';
    }
  }
  return out;
}

std::vector<std::string> table_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string body = line.substr(1);
  if (!body.empty() && body.back() == '|') body.pop_back();
  std::stringstream s(body);
  std::string cell;
  while (std::getline(s, cell, '|')) {
    const auto a = cell.find_first_not_of(' ');
    const auto b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

// Rounded coordinates keep the embedded meshes small (0.01 mm is below every error shown).
json rounded(double v, double step) { return std::round(v / step) * step; }

// Signed distance (mm) of each reconstruction vertex to the truth: the distance to the
// closest point, positive on the side the closest triangle's normal points to (above).
std::vector<double> signed_distances(const geom::Mesh& compared, const geom::Mesh& truth) {
  const geom::MeshQuery query(truth);
  std::vector<double> out;
  out.reserve(compared.vertices.size());
  for (const Eigen::Vector3d& p : compared.vertices) {
    const geom::ClosestPoint c = query.closest_point(p);
    const Eigen::Vector3i& t = truth.triangles[static_cast<std::size_t>(c.triangle)];
    const Eigen::Vector3d& a = truth.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d n = (truth.vertices[static_cast<std::size_t>(t[1])] - a)
                                  .cross(truth.vertices[static_cast<std::size_t>(t[2])] - a);
    out.push_back((p - c.point).dot(n) >= 0 ? c.distance : -c.distance);
  }
  return out;
}

json mesh_json(const geom::Mesh& mesh, const Eigen::Vector3d& centre) {
  json positions = json::array();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) positions.push_back(rounded(v[k] - centre[k], 0.01));
  }
  json indices = json::array();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) indices.push_back(t[k]);
  }
  return {{"positions", positions}, {"indices", indices}};
}

// The data of one 3D view: both meshes centred on the truth, the signed distances, and the
// colour scale's limit (the 95th percentile of |distance|, at least 0.1 mm).
json mesh_pair_json(const fs::path& stage_dir, const json& pair) {
  const geom::Mesh compared =
      geom::read_mesh((stage_dir / pair.at("reconstruction").get<std::string>()).string());
  const geom::Mesh truth =
      geom::read_mesh((stage_dir / pair.at("truth").get<std::string>()).string());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = -lo;
  for (const auto& v : truth.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const std::vector<double> d = signed_distances(compared, truth);
  std::vector<double> magnitude;
  for (double v : d) magnitude.push_back(std::abs(v));
  std::sort(magnitude.begin(), magnitude.end());
  const double limit =
      std::max(0.1, magnitude.empty() ? 0.0 : magnitude[magnitude.size() * 95 / 100]);
  json distances = json::array();
  for (double v : d) distances.push_back(rounded(v, 0.001));
  return {{"name", pair.at("name")},
          {"reconstruction", mesh_json(compared, centre)},
          {"truth", mesh_json(truth, centre)},
          {"distance", distances},
          {"limit_mm", limit},
          {"size_mm", (hi - lo).norm()}};
}

const char* kStyle = R"CSS(
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
h1 { border-bottom: 2px solid #444; } h2 { border-bottom: 1px solid #bbb; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: right; }
th { background: #eee; } td:first-child { text-align: left; }
pre { background: #f6f6f6; padding: 1em; overflow: auto; font-size: 0.85em; }
figure { display: inline-block; margin: 0.5em; max-width: 520px; vertical-align: top; }
figure img { max-width: 100%; border: 1px solid #ddd; }
.view { position: relative; display: inline-block; margin: 0.5em; }
.view canvas { border: 1px solid #999; cursor: grab; }
.controls { font-size: 0.9em; margin: 0.3em 0; }
.bar { width: 300px; height: 14px; background: linear-gradient(to right, #2040ff, #ffffff, #ff2020);
       border: 1px solid #888; }
.barlabels { width: 300px; display: flex; justify-content: space-between; font-size: 0.8em; }
body.focus > *:not(.focused) { display: none; }
.note { background: #fff3cd; border: 1px solid #e0c060; padding: 0.6em; }
)CSS";

// The 3D views: a small orbit control (drag rotates, wheel zooms), layer toggles, vertex
// colours blue (below the truth) - white - red (above) and a colour bar in mm. Logs a
// marker and each canvas' non-background pixel share for the browser test.
const char* kViewerScript = R"JS(
(function () {
  var views = JSON.parse(document.getElementById('mesh-data').textContent);
  function colour(d, limit) {
    var t = Math.max(-1, Math.min(1, d / limit));
    return t < 0 ? [1 + t, 1 + t, 1] : [1, 1 - t, 1 - t];
  }
  function geometry(mesh, colours) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(mesh.positions, 3));
    g.setIndex(mesh.indices);
    if (colours) g.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
    g.computeVertexNormals();
    return g;
  }
  var stats = [];
  views.forEach(function (v, i) {
    var host = document.getElementById('view-' + i);
    var renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
    renderer.setSize(640, 420);
    renderer.setClearColor(0xf0f0f0);
    host.appendChild(renderer.domElement);
    var scene = new THREE.Scene();
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    var light = new THREE.DirectionalLight(0xffffff, 0.6);
    light.position.set(1, -1, 2);
    scene.add(light);
    var colours = [];
    v.distance.forEach(function (d) { colours.push.apply(colours, colour(d, v.limit_mm)); });
    var recon = new THREE.Mesh(geometry(v.reconstruction, colours),
        new THREE.MeshLambertMaterial({vertexColors: true, side: THREE.DoubleSide}));
    var truth = new THREE.Mesh(geometry(v.truth, null),
        new THREE.MeshLambertMaterial({color: 0x999999, transparent: true, opacity: 0.45,
                                       side: THREE.DoubleSide}));
    scene.add(truth);
    scene.add(recon);
    var camera = new THREE.PerspectiveCamera(40, 640 / 420, 1, 20000);
    var orbit = {theta: -0.6, phi: 0.9, radius: 1.6 * v.size_mm};
    function draw() {
      camera.position.set(orbit.radius * Math.sin(orbit.phi) * Math.cos(orbit.theta),
                          orbit.radius * Math.sin(orbit.phi) * Math.sin(orbit.theta),
                          orbit.radius * Math.cos(orbit.phi));
      camera.up.set(0, 0, 1);
      camera.lookAt(0, 0, 0);
      renderer.render(scene, camera);
    }
    var canvas = renderer.domElement, drag = null;
    canvas.addEventListener('pointerdown', function (e) {
      drag = {x: e.clientX, y: e.clientY}; canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointermove', function (e) {
      if (!drag) return;
      orbit.theta -= (e.clientX - drag.x) * 0.01;
      orbit.phi = Math.max(0.05, Math.min(3.09, orbit.phi - (e.clientY - drag.y) * 0.01));
      drag = {x: e.clientX, y: e.clientY};
      draw();
    });
    canvas.addEventListener('pointerup', function () { drag = null; });
    canvas.addEventListener('wheel', function (e) {
      e.preventDefault();
      orbit.radius *= Math.exp(e.deltaY * 0.001);
      draw();
    }, {passive: false});
    host.querySelector('.layer-recon').addEventListener('change', function (e) {
      recon.visible = e.target.checked; draw();
    });
    host.querySelector('.layer-truth').addEventListener('change', function (e) {
      truth.visible = e.target.checked; draw();
    });
    draw();
    var gl = renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    var pixels = new Uint8Array(w * h * 4), drawn = 0;
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    for (var k = 0; k < pixels.length; k += 4) {
      if (Math.abs(pixels[k] - 240) + Math.abs(pixels[k + 1] - 240) +
          Math.abs(pixels[k + 2] - 240) > 12) drawn++;
    }
    stats.push(drawn / (w * h));
    console.log('tactile-report: canvas ' + i + ' ' + w + 'x' + h + ' non-background ' +
                (drawn / (w * h)).toFixed(4));
  });
  // report.html#view-N shows that view alone (headless screenshots do not scroll).
  var target = location.hash && document.getElementById(location.hash.substring(1));
  if (target) { target.classList.add('focused'); document.body.classList.add('focus'); }
  console.log('tactile-report: ready, ' + views.length + ' 3D views');
})();
)JS";

std::string figure_html(const fs::path& stage_dir, const json& figure) {
  const std::string data = base64(read_bytes(stage_dir / figure.at("file").get<std::string>()));
  return "<figure><img alt=\"" + escape(figure.at("caption")) + "\" src=\"data:image/png;base64," +
         data + "\"><figcaption>" + escape(figure.at("caption")) + "</figcaption></figure>\n";
}

std::string view_html(int index, const json& view) {
  std::ostringstream out;
  const double limit = view.at("limit_mm").get<double>();
  char label[32];
  std::snprintf(label, sizeof label, "%.2f", limit);
  out << "<div class=\"view\" id=\"view-" << index << "\"><h3>"
      << escape(view.at("name").get<std::string>()) << ": reconstruction over the ground truth</h3>"
      << "<p>Signed distance of each reconstruction vertex to the truth in the arm's base "
         "frame, before the alignment the tables use.</p>"
      << "<div class=\"controls\"><label><input type=\"checkbox\" class=\"layer-recon\" "
         "checked> reconstruction</label> <label><input type=\"checkbox\" "
         "class=\"layer-truth\" checked> ground truth</label> (drag: rotate, wheel: zoom)</div>"
      << "<div class=\"bar\"></div><div class=\"barlabels\"><span>-" << label
      << " mm (below)</span><span>0</span><span>+" << label << " mm (above)</span></div>"
      << "</div>\n";
  return out.str();
}

}  // namespace

std::string markdown_to_html(const std::string& markdown) {
  std::ostringstream out;
  std::stringstream in(markdown);
  std::string line;
  bool in_table = false, header_row = false, in_list = false;
  std::string paragraph;
  auto flush_paragraph = [&] {
    if (!paragraph.empty()) out << "<p>" << escape(paragraph) << "</p>\n";
    paragraph.clear();
  };
  while (std::getline(in, line)) {
    const bool table_line = !line.empty() && line[0] == '|';
    if (in_table && !table_line) {
      out << "</table>\n";
      in_table = false;
    }
    if (in_list && line.rfind("- ", 0) != 0) {
      out << "</ul>\n";
      in_list = false;
    }
    if (table_line) {
      flush_paragraph();
      if (!in_table) {
        out << "<table>\n";
        in_table = header_row = true;
      }
      if (line.find("---") != std::string::npos &&
          line.find_first_not_of("|-: ") == std::string::npos) {
        continue;
      }
      const char* tag = header_row ? "th" : "td";
      out << "<tr>";
      for (const std::string& cell : table_cells(line)) {
        out << "<" << tag << ">" << escape(cell) << "</" << tag << ">";
      }
      out << "</tr>\n";
      header_row = false;
    } else if (line.rfind("#", 0) == 0) {
      flush_paragraph();
      const auto level = std::min<std::size_t>(line.find_first_not_of('#'), 4);
      // The stage's own top heading sits below the report's stage heading.
      const std::size_t h = std::min<std::size_t>(level + 2, 6);
      out << "<h" << h << ">" << escape(line.substr(line.find_first_not_of("# "))) << "</h" << h
          << ">\n";
    } else if (line.rfind("- ", 0) == 0) {
      flush_paragraph();
      if (!in_list) out << "<ul>\n";
      in_list = true;
      out << "<li>" << escape(line.substr(2)) << "</li>\n";
    } else if (line.empty()) {
      flush_paragraph();
    } else {
      paragraph += (paragraph.empty() ? "" : " ") + line;
    }
  }
  flush_paragraph();
  if (in_table) out << "</table>\n";
  if (in_list) out << "</ul>\n";
  return out.str();
}

void write_report_html(const std::string& path, const std::string& run_folder,
                       const std::string& config_yaml, const json& run_info, const json& stages) {
  std::ostringstream body;
  json views = json::array();
  for (const json& record : stages) {
    const std::string name = record.at("stage").get<std::string>();
    const fs::path dir = fs::path(run_folder) / "stages" / name;
    const json& outputs = record.at("outputs");
    body << "<h2 id=\"" << escape(name) << "\">" << escape(record.value("title", name))
         << "</h2>\n";
    for (const json& table : outputs.at("tables")) {
      body << markdown_to_html(read_bytes(dir / table.at("markdown").get<std::string>()));
    }
    for (const json& figure : outputs.at("figures")) body << figure_html(dir, figure);
    for (const json& pair : outputs.at("meshes")) {
      views.push_back(mesh_pair_json(dir, pair));
      body << view_html(static_cast<int>(views.size() - 1), views.back());
    }
  }
  const std::string html_body = body.str();

  std::ostringstream timings;
  timings << "<table><tr><th>stage</th><th>status</th><th>seconds</th></tr>\n";
  for (const json& s : run_info.at("stages")) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.1f", s.at("seconds").get<double>());
    timings << "<tr><td>" << escape(s.at("name")) << "</td><td>" << escape(s.at("status"))
            << "</td><td>" << seconds << "</td></tr>\n";
  }
  timings << "</table>\n";

  const std::string_view three = three_js_source();
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       << "<title>tactile pipeline report</title><style>" << kStyle << "</style>"
       << "<script>window.addEventListener('error', function (e) {"
          " console.log('tactile-report: error ' + e.message); });</script></head><body>\n"
       << "<h1>tactile pipeline report</h1>\n<p>Toolkit "
       << escape(run_info.at("toolkit").at("version")) << ", finished "
       << escape(run_info.at("finished")) << (run_info.at("quick").get<bool>() ? ", quick run" : "")
       << ". Every table shows this run next to the thesis' numbers where the thesis has "
          "them.</p>\n"
       << html_body << "<h2>3D views</h2>\n";
  if (views.empty()) {
    page << "<p>No reconstruction in this run.</p>\n";
  } else if (three.empty()) {
    page << "<p class=\"note\" id=\"no-3d\">3D view not built: three.js was not available "
            "when this toolkit was built (npm missing or offline; see doc/pipeline.md).</p>\n";
  } else {
    page << "<p>The 3D views are next to each surface's table above.</p>\n";
  }
  page << "<h2>Timings</h2>\n"
       << timings.str() << "<h2>Configuration</h2>\n<pre>" << escape(config_yaml) << "</pre>\n"
       << "<h2>Run</h2>\n<pre>" << escape(run_info.dump(2)) << "</pre>\n"
       << "<script type=\"application/json\" id=\"mesh-data\">" << views.dump() << "</script>\n";
  if (!three.empty() && !views.empty()) {
    page << "<script>" << three << "</script>\n<script>" << kViewerScript << "</script>\n";
  } else {
    page << "<script>console.log('tactile-report: ready, 0 3D views');</script>\n";
  }
  page << "</body></html>\n";
  const std::string text = page.str();
  geom::write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace tactile::cli::pipeline
