// Agent output (`render --agent`, render::agent_csv) as the tests read it.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace beeview::test {

constexpr const char* kAgentCsvHeader = "eye,index,azimuth_deg,elevation_deg,r,g,b,dir_x,dir_y,dir_z";
using AgentRecord = std::array<double, 10>;  // the CSV's columns

// The records of an agent CSV (a test failure if the header or a row is not as documented).
inline std::vector<AgentRecord> parse_agent_csv(const std::string& csv) {
  std::vector<AgentRecord> rows;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, kAgentCsvHeader);
  while (std::getline(in, line)) {
    AgentRecord r;
    const int n = std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &r[0], &r[1], &r[2], &r[3],
                              &r[4], &r[5], &r[6], &r[7], &r[8], &r[9]);
    EXPECT_EQ(n, 10) << line;
    rows.push_back(r);
  }
  return rows;
}

// Camera -> world rotation of a camera looking along `forward` with the world
// +y as its up hint: columns right, up, backward (camera.h), from cross
// products here.
inline Eigen::Matrix3d look_rotation(const Eigen::Vector3d& forward) {
  const Eigen::Vector3d f = forward.normalized();
  const Eigen::Vector3d right = f.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d up = right.cross(f);
  Eigen::Matrix3d r;
  r << right, up, -f;
  return r;
}

// The viewing direction of (azimuth, elevation) in the camera frame
// (docs/renderer.md): (cos e sin a, sin e, -cos e cos a).
inline Eigen::Vector3d camera_direction(double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * M_PI / 180, e = elevation_deg * M_PI / 180;
  return {std::cos(e) * std::sin(a), std::sin(e), -std::cos(e) * std::cos(a)};
}

// Every record's dir is its own (azimuth, elevation) direction turned by
// `camera_to_world`, a unit vector, to 1e-6; returns how many were checked.
inline std::size_t expect_agent_directions(const std::vector<AgentRecord>& rows, const Eigen::Matrix3d& camera_to_world) {
  for (const AgentRecord& r : rows) {
    const Eigen::Vector3d want = camera_to_world * camera_direction(r[2], r[3]);
    const Eigen::Vector3d got(r[7], r[8], r[9]);
    EXPECT_NEAR(got.norm(), 1, 1e-12) << "eye " << r[0] << " index " << r[1];
    EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-6) << "eye " << r[0] << " index " << r[1] << ": got "
                                                        << got.transpose() << ", want " << want.transpose();
  }
  return rows.size();
}

}  // namespace beeview::test
