#include "host_ai/calibration/body_gain.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Dense>

namespace skuba::ai {

BodyGainFit fit_body_gain(const std::vector<BodyGainSample> &samples, const BodyGainFitOptions &options)
{
    BodyGainFit fit;
    const std::size_t n = samples.size();
    fit.samples = n;
    if (n < 3) {
        return fit;
    }
    // The paper's Kronecker form: row block k is I3 (x) c_k^T (3 x 9), vec(E) row-major,
    // stacked over the samples, then sqrt(lambda) * I9 rows pulling vec(E) to vec(I).
    const Eigen::Index rows = static_cast<Eigen::Index>(3 * n);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(rows + 9, 9);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(rows + 9);
    Eigen::MatrixXd xc(static_cast<Eigen::Index>(n), 3);
    for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Index r = static_cast<Eigen::Index>(3 * k);
        for (int i = 0; i < 3; ++i) {
            a.block<1, 3>(r + i, 3 * i) = samples[k].commanded.transpose();
            b(r + i) = samples[k].measured(i);
        }
        xc.row(static_cast<Eigen::Index>(k)) = samples[k].commanded.transpose();
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> plain(a.topRows(rows));
    plain.setThreshold(options.rank_threshold);
    fit.rank = static_cast<int>(plain.rank());
    const double sq = std::sqrt(std::max(0.0, options.regularisation));
    const Eigen::Matrix3d eye = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 9; ++i) {
        a(rows + i, i) = sq;
        b(rows + i) = sq * eye(i / 3, i % 3);
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    qr.setThreshold(options.rank_threshold);
    const Eigen::VectorXd vec_e = qr.solve(b);
    for (int i = 0; i < 9; ++i) {
        fit.e(i / 3, i % 3) = vec_e(i);
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(xc);
    const Eigen::Vector3d sv = svd.singularValues();
    fit.condition_number = sv(2) > 0.0 ? sv(0) / sv(2) : INFINITY;
    double sum = 0.0;
    for (const BodyGainSample &s : samples) {
        sum += (fit.e * s.commanded - s.measured).squaredNorm();
    }
    fit.residual_rms = std::sqrt(sum / static_cast<double>(n));
    const double det = fit.e.determinant();
    fit.ok = vec_e.allFinite() && std::isfinite(det) && std::abs(det) > 1e-3 && fit.condition_number < 1e6;
    return fit;
}

std::string format_calibration(const Calibration &c)
{
    std::ostringstream os;
    os.precision(9);
    os << "skuba-calibration 1\n";
    os << "carpet " << (c.carpet.empty() ? std::string("unknown") : c.carpet) << "\n";
    os << "E";
    for (int i = 0; i < 9; ++i) {
        os << " " << c.fit.e(i / 3, i % 3);
    }
    os << "\n";
    os << "samples " << c.fit.samples << "\nrank " << c.fit.rank << "\ncondition " << c.fit.condition_number
       << "\nresidual " << c.fit.residual_rms << "\n";
    os << "max_speed_m_s " << c.max_speed_m_s << "\nmax_omega_rad_s " << c.max_omega_rad_s << "\n";
    return os.str();
}

std::optional<Calibration> parse_calibration(const std::string &text, std::string *error)
{
    auto fail = [&](const std::string &why) -> std::optional<Calibration> {
        if (error != nullptr) {
            *error = why;
        }
        return std::nullopt;
    };
    std::istringstream in(text);
    std::string line;
    if (!std::getline(in, line) || line.rfind("skuba-calibration 1", 0) != 0) {
        return fail("not a skuba-calibration 1 file");
    }
    Calibration c;
    bool have_e = false;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string key;
        if (!(ls >> key)) {
            continue;
        }
        if (key == "carpet") {
            ls >> c.carpet;
        } else if (key == "E") {
            for (int i = 0; i < 9; ++i) {
                double v = 0.0;
                if (!(ls >> v) || !std::isfinite(v)) {
                    return fail("E needs 9 finite numbers");
                }
                c.fit.e(i / 3, i % 3) = v;
            }
            have_e = true;
        } else if (key == "samples") {
            ls >> c.fit.samples;
        } else if (key == "rank") {
            ls >> c.fit.rank;
        } else if (key == "condition") {
            ls >> c.fit.condition_number;
        } else if (key == "residual") {
            ls >> c.fit.residual_rms;
        } else if (key == "max_speed_m_s") {
            if (!(ls >> c.max_speed_m_s) || !(c.max_speed_m_s > 0.0) || !std::isfinite(c.max_speed_m_s)) {
                return fail("bad max_speed_m_s");
            }
        } else if (key == "max_omega_rad_s") {
            if (!(ls >> c.max_omega_rad_s) || !(c.max_omega_rad_s > 0.0) ||
                !std::isfinite(c.max_omega_rad_s)) {
                return fail("bad max_omega_rad_s");
            }
        } // unknown keys are ignored (newer files)
    }
    if (!have_e) {
        return fail("no E line");
    }
    const double det = c.fit.e.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-3) {
        return fail("E is not invertible");
    }
    c.fit.ok = true;
    return c;
}

std::optional<Calibration> load_calibration(const std::string &path, std::string *error)
{
    std::ifstream f(path);
    if (!f) {
        if (error != nullptr) {
            *error = "cannot read " + path;
        }
        return std::nullopt;
    }
    std::ostringstream ss;
    ss << f.rdbuf();
    return parse_calibration(ss.str(), error);
}

bool save_calibration(const std::string &path, const Calibration &c)
{
    std::ofstream f(path);
    f << format_calibration(c);
    return static_cast<bool>(f);
}

BodyCorrection body_correction(const Calibration &c)
{
    BodyCorrection bc;
    const Eigen::Matrix3d inv = c.fit.e.inverse();
    for (int i = 0; i < 9; ++i) {
        bc.e_inverse[static_cast<std::size_t>(i)] = inv(i / 3, i % 3);
    }
    bc.max_speed_m_s = c.max_speed_m_s;
    bc.max_omega_rad_s = c.max_omega_rad_s;
    return bc;
}

} // namespace skuba::ai
