// Writes cloud.nvdb for scripts/nanovdb/cloud.pbrt: a dense 200³ fog ball with banded density
// (up to 3), voxel size 0.01 over [−1, 1]³, ZIP-compressed, for timing lightpath's sparse-grid
// medium (BENCHMARKS.md). Build and run from the repository root:
//
//   g++ -std=c++17 -O2 scripts/nanovdb/make_cloud.cpp -lz -o /tmp/make_cloud && /tmp/make_cloud scripts/nanovdb/cloud.nvdb
#define NANOVDB_USE_ZIP
#include <nanovdb/util/GridBuilder.h>
#include <nanovdb/util/IO.h>

#include <cmath>
#include <cstdio>

using nanovdb::Coord;

int main(int argc, char **argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUTPUT.nvdb\n", argv[0]);
        return 1;
    }
    nanovdb::GridBuilder<float> builder(0.0f, nanovdb::GridClass::FogVolume);
    builder(
        [](const Coord &c) {
            const double x = c[0] - 100, y = c[1] - 100, z = c[2] - 100, r = std::sqrt(x * x + y * y + z * z);
            if (r > 95) return 0.0f;
            const double bands = 0.5 + 0.5 * std::sin(0.13 * c[0]) * std::cos(0.11 * c[1] + 0.07 * c[2]);
            return float((1 - r / 95) * bands * 3);
        },
        nanovdb::CoordBBox(Coord(0), Coord(199)));
    nanovdb::io::writeGrid(argv[1], builder.getHandle(0.01, nanovdb::Vec3d(-1.0), "density"), nanovdb::io::Codec::ZIP);
    return 0;
}
