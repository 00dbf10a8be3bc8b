#pragma once
// Pictures of `softgrain analyze` (docs/micromechanics.md): the rose of
// contact-normal directions (all, strong, weak) with the fabric tensor's
// second-order curve, and the force chains drawn over the grains.
#include "core/micromechanics.hpp"

#include <opencv2/core.hpp>

#include <vector>

namespace sg::app {

// Rose histogram of normal directions over [0, pi) in `bins` bins centred on
// k pi / bins, as a density in 1/rad (each normal n counted once; -n is the
// same direction).
std::vector<double> normal_rose(const std::vector<Vec2>& normals, int bins);

// Polar plot: rose of each set (drawn over [0, 2 pi), symmetric) and the
// curve (1 / pi) (1 + 2 (phi1 - phi2) cos 2 (theta - angle)) of its fabric.
cv::Mat3b fabric_figure(const ContactNetwork& n, const FabricSet& f, int bins = 18);

// Grains (rigid grey, soft blue), walls, and one line per grain-grain contact
// between the two centres, width proportional to fn / <fn>, coloured by type
// (rigid-rigid black, rigid-soft red, soft-soft blue). At most max_side px.
cv::Mat3b force_chain_figure(const ContactNetwork& n, const Micromechanics& m, int max_side = 1200);

// Step plot of the normal-force PDF against fn / <fn> (seed 002 fig. 11).
cv::Mat3b force_pdf_figure(const ForcePdf& p);

}  // namespace sg::app
