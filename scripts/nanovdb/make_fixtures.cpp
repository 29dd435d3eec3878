// Writes the NanoVDB test files of crates/lightpath-scene/tests/data/nanovdb/ with the official
// NanoVDB library (OpenVDB's nanovdb headers, Debian's libnanovdb-dev, NanoVDB 32.4), and the
// values its own trilinear sampler reads at world points, so that lightpath's reader is checked
// against the library rather than against itself. Build and run (from the repository root):
//
//   apt-get install libnanovdb-dev zlib1g-dev
//   g++ -std=c++17 -O2 scripts/nanovdb/make_fixtures.cpp -lz -o /tmp/make_nvdb_fixtures
//   /tmp/make_nvdb_fixtures crates/lightpath-scene/tests/data/nanovdb
#define NANOVDB_USE_ZIP
#include <nanovdb/util/GridBuilder.h>
#include <nanovdb/util/IO.h>
#include <nanovdb/util/SampleFromVoxels.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using nanovdb::Coord;

// A sparse density: a smooth lump of varying values around the origin (many leaves, some at
// negative coordinates), one 8³ block of constant value (pruned into a tile of a lower
// node), one 128³ block of constant value (a tile of an upper node) and zero elsewhere.
static float density(const Coord &c) {
    const int i = c[0], j = c[1], k = c[2];
    if (i >= 128 && i < 256 && j >= 0 && j < 128 && k >= -128 && k < 0) return 0.25f;
    if (i >= 40 && i < 48 && j >= 0 && j < 8 && k >= 0 && k < 8) return 2.0f;
    const double r = std::sqrt(double(i * i + j * j + k * k));
    if (r >= 18.0) return 0.0f;
    return float((1.0 - r / 18.0) * (1.2 + 0.5 * std::sin(0.7 * i) * std::cos(0.4 * j + 0.3 * k)));
}

static float temperature(const Coord &c) {
    const double r = std::sqrt(double(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
    return r >= 12.0 ? 0.0f : float(1500.0 + 3000.0 * (1.0 - r / 12.0));
}

// Index to world: a rotation about an oblique axis, a voxel size of 0.05 and a translation,
// so that a reader that transposes the matrix or drops the translation reads other voxels.
static nanovdb::Map map() {
    const double a = 0.6, s = 0.05;
    const double ux = 0.48, uy = 0.6, uz = 0.64; // unit axis
    const double c = std::cos(a), sn = std::sin(a), t = 1 - c;
    double r[3][3] = {{t * ux * ux + c, t * ux * uy - sn * uz, t * ux * uz + sn * uy},
                      {t * ux * uy + sn * uz, t * uy * uy + c, t * uy * uz - sn * ux},
                      {t * ux * uz - sn * uy, t * uy * uz + sn * ux, t * uz * uz + c}};
    double m[3][3], inv[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            m[i][j] = s * r[i][j];
            inv[j][i] = r[i][j] / s; // the inverse of a scaled rotation: its transpose over s
        }
    nanovdb::Map map;
    const double translate[3] = {0.3, -0.2, 0.5};
    map.set(m, inv, translate, 1.0);
    return map;
}

template <typename F>
static nanovdb::GridHandle<> build(F f, const nanovdb::CoordBBox &box, const std::string &name) {
    nanovdb::GridBuilder<float> builder(0.0f, nanovdb::GridClass::FogVolume);
    builder(f, box);
    return builder.getHandle(map(), name);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
        return 1;
    }
    const std::string dir = argv[1];
    auto d = build(density, nanovdb::CoordBBox(Coord(-20, -20, -128), Coord(255, 127, 20)), "density");
    auto t = build(temperature, nanovdb::CoordBBox(Coord(-13), Coord(13)), "temperature");
    std::vector<nanovdb::GridHandle<>> both;
    both.push_back(std::move(d));
    both.push_back(std::move(t));
    nanovdb::io::writeGrids(dir + "/sparse_zip.nvdb", both, nanovdb::io::Codec::ZIP);

    // A small uncompressed grid: 6 × 5 × 4 voxels from (2, 3, 1), the outer layer zero, voxel
    // size 0.1, offset by (0.5, 0.25, 0); its values also go to a pbrt uniformgrid fragment
    // with the same samples at its cells' centres.
    auto small = [](const Coord &c) {
        const int i = c[0] - 2, j = c[1] - 3, k = c[2] - 1;
        if (i <= 0 || j <= 0 || k <= 0 || i >= 5 || j >= 4 || k >= 3) return 0.0f;
        return float(1 + i + 2 * j + 3 * k) * 0.5f;
    };
    nanovdb::GridBuilder<float> sb(0.0f, nanovdb::GridClass::FogVolume);
    {
        // Set through an accessor, so that the zero layer is active too: the grid's world box
        // (from its active voxels) then covers the whole 6 × 5 × 4 block, as the uniformgrid's.
        auto acc = sb.getAccessor();
        for (int k = 1; k <= 4; ++k)
            for (int j = 3; j <= 7; ++j)
                for (int i = 2; i <= 7; ++i) acc.setValue(Coord(i, j, k), small(Coord(i, j, k)));
    }
    nanovdb::io::writeGrid(dir + "/small.nvdb", sb.getHandle(0.1, nanovdb::Vec3d(0.5, 0.25, 0.0), "density"));
    {
        FILE *f = std::fopen((dir + "/small_uniformgrid.txt").c_str(), "w");
        // Voxel (i, j, k) sits at world 0.1·(i, j, k) + offset; a uniformgrid's sample n of nx
        // at p0 + (n + ½)/nx·(p1 − p0): p0 half a voxel below the first voxel.
        std::fprintf(f, "\"integer nx\" 6 \"integer ny\" 5 \"integer nz\" 4 \"point3 p0\" [%.9g %.9g %.9g] "
                        "\"point3 p1\" [%.9g %.9g %.9g] \"float density\" [",
                     0.5 + 0.1 * 1.5, 0.25 + 0.1 * 2.5, 0.1 * 0.5, 0.5 + 0.1 * 7.5, 0.25 + 0.1 * 7.5, 0.1 * 4.5);
        for (int k = 1; k <= 4; ++k)
            for (int j = 3; j <= 7; ++j)
                for (int i = 2; i <= 7; ++i) std::fprintf(f, " %.9g", double(small(Coord(i, j, k))));
        std::fprintf(f, " ]\n");
        std::fclose(f);
    }

    // Negative values: the temperature grid less 1000 K (its background too), which pbrt reads
    // through its offset, beside a positive density and a density with a negative lump.
    {
        nanovdb::GridBuilder<float> cold(-1000.0f, nanovdb::GridClass::Unknown);
        cold([](const Coord &c) { return temperature(c) - 1000.0f; }, nanovdb::CoordBBox(Coord(-13), Coord(13)));
        auto lump = [](float peak, double radius) {
            return [=](const Coord &c) {
                const double r = std::sqrt(double(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
                return r >= radius ? 0.0f : float(peak * (1.0 - r / radius));
            };
        };
        std::vector<nanovdb::GridHandle<>> three;
        three.push_back(build(lump(1.0f, 12.0), nanovdb::CoordBBox(Coord(-13), Coord(13)), "density"));
        three.push_back(cold.getHandle(map(), "temperature"));
        three.push_back(build(lump(-0.25f, 4.0), nanovdb::CoordBBox(Coord(-5), Coord(5)), "negative"));
        nanovdb::io::writeGrids(dir + "/negative.nvdb", three, nanovdb::io::Codec::ZIP);
    }

    // A grid of doubles, which pbrt (and lightpath) do not read.
    nanovdb::GridBuilder<double> dbl(0.0, nanovdb::GridClass::FogVolume);
    dbl([](const Coord &) { return 1.0; }, nanovdb::CoordBBox(Coord(0), Coord(3)));
    nanovdb::io::writeGrid(dir + "/double.nvdb", dbl.getHandle(1.0, nanovdb::Vec3d(0), "density"),
                           nanovdb::io::Codec::ZIP);

    // What the library reads: tree statistics, then world point → trilinear value per grid.
    FILE *out = std::fopen((dir + "/sparse_values.txt").c_str(), "w");
    for (int g = 0; g < 2; ++g) {
        const auto *grid = both[g].grid<float>();
        const auto &tree = grid->tree();
        std::fprintf(out, "grid %s leaves %u lower %u upper %u tiles %u %u %u\n", grid->gridName(),
                     tree.nodeCount(0), tree.nodeCount(1), tree.nodeCount(2), grid->tree().data()->mTileCount[0],
                     grid->tree().data()->mTileCount[1], grid->tree().data()->mTileCount[2]);
        const auto &wb = grid->worldBBox();
        std::fprintf(out, "world_bbox %.17g %.17g %.17g %.17g %.17g %.17g\n", wb.min()[0], wb.min()[1],
                     wb.min()[2], wb.max()[0], wb.max()[1], wb.max()[2]);
        nanovdb::SampleFromVoxels<nanovdb::FloatTree, 1, false> sample(tree);
        std::mt19937_64 rng(7 + g);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        auto emit = [&](const nanovdb::Vec3d &p) {
            const auto q = grid->worldToIndex(p);
            std::fprintf(out, "%.9g %.9g %.9g %.9g\n", p[0], p[1], p[2], double(sample(q)));
        };
        // Points spread over the world box and a little beyond it.
        for (int n = 0; n < 600; ++n) {
            nanovdb::Vec3d p;
            for (int a = 0; a < 3; ++a) p[a] = wb.min()[a] + (u(rng) * 1.1 - 0.05) * (wb.max()[a] - wb.min()[a]);
            emit(p);
        }
        // And points near the voxels that hold values (the lump, the small tile, the big one).
        const nanovdb::Vec3d centres[3] = {{0, 0, 0}, {44, 4, 4}, {190, 60, -60}};
        const double spans[3] = {22, 8, 70};
        for (int n = 0; n < 900; ++n) {
            const auto &c = centres[n % 3];
            nanovdb::Vec3d i;
            for (int a = 0; a < 3; ++a) i[a] = c[a] + (u(rng) * 2 - 1) * spans[n % 3];
            emit(grid->indexToWorld(i));
        }
    }
    std::fclose(out);
    return 0;
}
