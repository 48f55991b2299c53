#include "flexfold/render/ColorMap.h"

#include <cmath>
#include <stdexcept>

namespace flexfold {

namespace {

using Table = unsigned char[9][3];

// Samples at t = 0, 1/8, …, 1.
const Table kViridis = {{68, 1, 84},    {71, 45, 123},  {59, 82, 139},
                        {44, 114, 142}, {33, 145, 140}, {40, 174, 128},
                        {94, 201, 98},  {173, 220, 48}, {253, 231, 37}};
const Table kCoolWarm = {{59, 76, 192},   {98, 130, 234},  {141, 176, 254},
                         {184, 208, 249}, {221, 221, 221}, {245, 196, 173},
                         {244, 154, 123}, {222, 96, 77},   {180, 4, 38}};
const Table kBlueWhiteRed = {{33, 102, 172},  {67, 147, 195},  {146, 197, 222},
                             {209, 229, 240}, {247, 247, 247}, {253, 219, 199},
                             {244, 165, 130}, {214, 96, 77},   {178, 24, 43}};

SimTK::Vec3 lookup(const Table& table, double t) {
    if (std::isnan(t)) return SimTK::Vec3(0.5);
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    const double x = t * 8.0;
    int i = static_cast<int>(std::floor(x));
    if (i >= 8) i = 7;
    const double f = x - i;
    SimTK::Vec3 c;
    for (int k = 0; k < 3; ++k) {
        c[k] = ((1 - f) * table[i][k] + f * table[i + 1][k]) / 255.0;
    }
    return c;
}

}  // namespace

SimTK::Vec3 evaluateColorMap(ColorMap map, double t) {
    switch (map) {
        case ColorMap::Viridis:
            return lookup(kViridis, t);
        case ColorMap::CoolWarm:
            return lookup(kCoolWarm, t);
        case ColorMap::BlueWhiteRed:
            return lookup(kBlueWhiteRed, t);
    }
    return lookup(kViridis, t);
}

std::string getColorMapName(ColorMap map) {
    switch (map) {
        case ColorMap::Viridis:
            return "viridis";
        case ColorMap::CoolWarm:
            return "coolwarm";
        case ColorMap::BlueWhiteRed:
            return "bluewhitered";
    }
    return "viridis";
}

ColorMap colorMapFromName(const std::string& name) {
    if (name == "viridis") return ColorMap::Viridis;
    if (name == "coolwarm") return ColorMap::CoolWarm;
    if (name == "bluewhitered") return ColorMap::BlueWhiteRed;
    throw std::invalid_argument("unknown colour map '" + name +
                                "' (allowed: viridis, coolwarm, bluewhitered)");
}

}  // namespace flexfold
