// tactile.sense: orientation from gyroscope, accelerometer and magnetometer samples.
#include <cmath>
#include <optional>

#include "common.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/sense/orientation.hpp"

namespace tactile::python {

void bind_sense(py::module_& m) {
  m.def(
      "madgwick",
      [](py::handle gyr, py::handle acc, py::handle mag, double rate_hz, double gain,
         const std::string& variant, std::optional<Eigen::Vector4d> q0) {
        const Points g = to_points(gyr, "gyr");
        const Points a = to_points(acc, "acc");
        if (a.size() != g.size())
          throw InputError("acc", "has " + std::to_string(a.size()) + " rows, gyr has " +
                                      std::to_string(g.size()));
        Points h;
        if (!mag.is_none()) {
          h = to_points(mag, "mag");
          if (h.size() != g.size())
            throw InputError("mag", "has " + std::to_string(h.size()) + " rows, gyr has " +
                                        std::to_string(g.size()));
        }
        if (!(std::isfinite(rate_hz) && rate_hz > 0))
          throw InputError("rate_hz", "must be finite and > 0");
        sense::OrientationOptions options;
        options.filter = sense::OrientationFilter::Madgwick;
        options.variant = sense::parse_madgwick_variant(variant);
        options.beta = gain;
        options.sample_period = 1.0 / rate_hz;
        options.use_mag = !h.empty();
        if (q0) {
          if (!q0->allFinite()) throw InputError("q0", "has a non-finite entry");
          options.q0 = Eigen::Quaterniond((*q0)[0], (*q0)[1], (*q0)[2], (*q0)[3]);
        }
        std::vector<Eigen::Quaterniond> q;
        {
          py::gil_scoped_release release;
          sense::Recording recording;
          recording.channels.mag = !h.empty();
          recording.frames.resize(g.size());
          for (std::size_t i = 0; i < g.size(); ++i) {
            sense::SensorFrame& f = recording.frames[i];
            f.t = static_cast<double>(i) / rate_hz;
            f.gyro = g[i];
            f.acc = a[i];
            if (!h.empty()) f.mag = h[i];
          }
          q = sense::estimate_orientation(recording, options, "madgwick");
        }
        py::array_t<double> out({static_cast<py::ssize_t>(q.size()), py::ssize_t{4}});
        double* data = out.mutable_data();
        for (std::size_t i = 0; i < q.size(); ++i) {
          data[4 * i] = q[i].w();
          data[4 * i + 1] = q[i].x();
          data[4 * i + 2] = q[i].y();
          data[4 * i + 3] = q[i].z();
        }
        return out;
      },
      py::arg("gyr"), py::arg("acc"), py::arg("mag") = py::none(), py::arg("rate_hz") = 256.0,
      py::arg("gain") = 0.1, py::arg("variant") = "reference", py::arg("q0") = py::none(),
      R"(madgwick(gyr, acc, mag=None, rate_hz=256.0, gain=0.1, variant="reference", q0=None)
    -> (N, 4) float64 quaternions (w, x, y, z)

Madgwick's orientation filter (thesis Eq 3.2) over N samples taken at rate_hz (Hz): the
IMU update, or the MARG update when mag is given. gyr: (N, 3) rad/s; acc and mag: (N, 3)
in any unit (only directions matter), sensor frame. gain: beta (rad/s). variant:
"reference" (Madgwick's MATLAB code) or "xio-c" (x-io's C code). q0: start state (w, x,
y, z), used as given; None starts from the first sample (tilt from acc, heading from mag
with the MARG update), as `tactile orient` does. Row i is the orientation after sample i,
sensor -> Earth (z up; x magnetic north with mag). doc/orientation.md.)");
}

}  // namespace tactile::python
