// The simulator's CSV output: one file per stream (in_csv == true) and per
// annotation, in the layouts the csv data source and configs/study/uav_ugv.yaml
// read. Each file is written whole or not at all (temporary file + rename).
//
// Layouts (header row, then one row per sample; `t` is the stamp in seconds
// with nine decimals, exactly as kestrel::FormatSeconds prints it):
//
//   kind       header
//   kImu       t,ax,ay,az,wx,wy,wz
//   kPose      t,x,y,z,qx,qy,qz,qw
//   kOdometry  t,x,y,z                      (position only; orientation and twist are bag-only)
//   kPosition  t,x,y,z
//   kRange     t,range
//   kVelocity  t,vx,vy,vz
//   kFlag      t,value                      0 or 1
//   kBias      t,bax,bay,baz,bgx,bgy,bgz
// Values are printed as the shortest decimal that reads back as the same double
// (up to 17 significant digits), so the CSV and the bag hold identical values.
//   SimIntervals  t_start,t_end             both FormatSeconds
#pragma once

#include <string>

#include "sim_streams.hpp"

namespace kestrel::sim {

/// Writes <dir>/<name>.csv for every stream with in_csv and every annotation;
/// creates `dir` if needed. Checks every stream first (CheckStream), so a bad
/// stream leaves no file of this call behind. Throws kestrel::Error naming the
/// file on any failure (bad sample, cannot create or write, disk full).
void WriteCsv(const SimData& data, const std::string& dir);

}  // namespace kestrel::sim
