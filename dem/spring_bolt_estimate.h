#pragma once

// The classical elastic estimate of how the bolts of a single-lap joint share its load: each
// plate a bar between the bolt columns, each bolt a shear spring of Huth's fastener flexibility.
// It is what a joint designer sets beside the model's bolt loads.

#include <vector>

namespace fdem::dem {

/// Huth's fastener flexibility (H. Huth, "Influence of fastener flexibility on the prediction of
/// load transfer and fatigue life for multiple-row joints", ASTM STP 927, 1986) of a single-shear
/// joint (n = 1), m/N:
///   C = ((t1 + t2) / (2 d))^a (b / n) (1/(t1 E1) + 1/(n t2 E2) + 1/(2 t1 Eb) + 1/(2 n t2 Eb)),
/// with Huth's a = 2/3, b = 4.2 for bolted graphite/epoxy (his constants for composite plates; he
/// gives none for glass fibre, so these stand for the class).
struct HuthFlexibility {
  double t1 = 0.0, t2 = 0.0; ///< the two plates' thicknesses, m
  double d = 0.0;            ///< the bolt's diameter, m
  double E1 = 0.0, E2 = 0.0; ///< the plates' moduli along the load, Pa
  double Eb = 210e9;         ///< the bolt's (steel), Pa
  double a = 2.0 / 3.0, b = 4.2;
  double flexibility() const;
};

/// The plates and the bolt pattern of the estimate: `columns` bolt columns along the load, `pitch`
/// apart, `rows` bolts in each (sharing its load equally), each plate of axial stiffness EA (N)
/// over the joint's width; the upper plate pulled beyond the last column, the lower held beyond the
/// first.
struct SpringBoltJoint {
  unsigned columns = 1, rows = 1;
  double pitch = 0.0;                    ///< m
  double EA_upper = 0.0, EA_lower = 0.0; ///< N
  double bolt_flexibility = 0.0;         ///< m/N, of one bolt (HuthFlexibility)
};

/// Each column's share of the load (summing to 1), first column (smallest x) first: the bolts'
/// slips C F_i differ between neighbouring columns by the two plates' stretches over the pitch,
///   C (F_{i+1} - F_i) / rows = pitch (sum_{k<=i} F_k / EA_upper - sum_{k>i} F_k / EA_lower),
/// with sum F = 1. Rigid bolts (C = 0) put the load on the end columns; flexible ones share it
/// evenly. Throws std::invalid_argument for no column or a non-positive stiffness or pitch.
std::vector<double> spring_bolt_shares(const SpringBoltJoint& joint);

} // namespace fdem::dem
