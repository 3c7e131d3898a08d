// Spin images side by side with PCL's pcl::SpinImageEstimation, in one run, on one core: the same
// mesh (bun_zipper.ply), the same number of shingles and the same radius (rho of the defaults,
// 25 % of the diagonal). shapeprint's time is its whole "spin images" stage (shingle extraction
// with connectivity, smoothed normal, image, code); PCL's is compute() for keypoints at the mesh
// vertices nearest to shapeprint's shingle centres (with their area-weighted vertex normals as
// axes), over all vertices, image width 8. Built only when PCL is installed
// (scripts/install-peers.sh).
//
//   build/bench/spin_image_peer [--repeats R]     (reads $SHAPEPRINT_DATA or ../shared/data)
#include <pcl/features/spin_image.h>
#include <pcl/point_types.h>
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

#include "report_errors.h"
#include "shapeprint/geometry/point_grid.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

using namespace shapeprint;

int bench_main(int argc, char** argv) {
  CLI::App app{"spin images: shapeprint against PCL"};
  int repeats = 3;
  std::string file = "bunny/reconstruction/bun_zipper.ply";
  app.add_option("--repeats", repeats, "runs of each; the fastest counts (default 3)");
  app.add_option("--mesh", file, "mesh under the shared data folder");
  CLI11_PARSE(app, argc, argv);
  const tbb::global_control one_core(tbb::global_control::max_allowed_parallelism, 1);
  const auto path = fixtures::data_file(file);
  if (!path) {
    std::fprintf(stderr, "%s: error: %s: not in the shared data (set SHAPEPRINT_DATA)\n", argv[0],
                 file.c_str());
    return 1;
  }
  const Surface mesh = read_surface(*path);
  const FingerprintParams params =
      resolve_parameters(ParameterRequest{}, bounding_box_diagonal(mesh));

  double ours = 1e300;
  ShapeSignatures signatures;
  for (int r = 0; r < repeats; ++r) {
    StageTimes times;
    signatures = compute_signatures(mesh, params, &times);
    ours = std::min(ours, times.spin_images);
  }

  const Surface cloud = as_oriented_cloud(mesh);
  pcl::PointCloud<pcl::PointXYZ>::Ptr surface(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  for (std::size_t i = 0; i < cloud.vertices.size(); ++i) {
    const Eigen::Vector3f p = cloud.vertices[i].cast<float>(), n = cloud.normals[i].cast<float>();
    surface->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    normals->push_back(pcl::Normal(n.x(), n.y(), n.z()));
  }
  const PointGrid vertices(cloud.vertices, params.sampling.delta);
  // PCL takes the normals of the keypoints (the spin axes); the support-angle test that would need
  // the surface's normals is off.
  pcl::PointCloud<pcl::PointXYZ>::Ptr keypoints(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr axes(new pcl::PointCloud<pcl::Normal>);
  for (const SurfacePoint& s : signatures.samples) {
    const int v = vertices.nearest(s.position);
    keypoints->push_back((*surface)[v]);
    axes->push_back((*normals)[v]);
  }

  double theirs = 1e300;
  std::size_t images = 0;
  for (int r = 0; r < repeats; ++r) {
    pcl::SpinImageEstimation<pcl::PointXYZ, pcl::Normal, pcl::Histogram<153>> estimation(8, 0.0, 0);
    estimation.setInputCloud(keypoints);
    estimation.setSearchSurface(surface);
    estimation.setInputNormals(axes);
    estimation.setRadiusSearch(params.shingles.rho);
    pcl::PointCloud<pcl::Histogram<153>> out;
    const auto start = std::chrono::steady_clock::now();
    estimation.compute(out);
    theirs = std::min(
        theirs, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    images = out.size();
  }
  std::printf(
      "| mesh | vertices | shingles | radius | shapeprint s | PCL SpinImageEstimation s | PCL / "
      "shapeprint |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::printf("| %s | %zu | %zu (PCL: %zu) | %.4g | %.3f | %.3f | %.1f |\n",
              shape_name(file).c_str(), mesh.vertices.size(), signatures.samples.size(), images,
              params.shingles.rho, ours, theirs, theirs / ours);
  return 0;
}

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
