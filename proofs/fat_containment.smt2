; Proof obligation X2-F (proofs/octree-completeness.md, "Enlarged
; memberships"): the octree holds a primitive by an axis-aligned box F (its
; membership shape), and the index's containment test, passed, means the
; shape S lies inside F, so a leaf that holds F holds every leaf S meets.
; Code: `Index::Impl::Refit` and `FatHolds` (src/core/index/index.cpp):
; at a refit F = [fl(lo_B - mu), fl(hi_B + mu)] per axis, B = BoundsOf(S)
; (mu the margin, 0 for a static primitive); the test is lo_F <= lo_B and
; hi_B <= hi_F per axis, exact comparisons of doubles.
; Assumption A-BOUNDS (test: unit:bounds contain the primitive): BoundsOf
; is conservative, lo_B <= every point of S <= hi_B per axis.
; Queries, each expected unsat:
;  (1) the containment chain on one axis (reals): a point x of S with
;      lo_B <= x <= hi_B, and the test passed, lies in [lo_F, hi_F];
;  (2) the refit holds the bounds (IEEE binary64, round to nearest even):
;      for finite lo_B, hi_B and a margin mu >= 0, fl(lo_B - mu) <= lo_B and
;      fl(hi_B + mu) >= hi_B, so the test passes right after a refit (and
;      Validate's X2 check with it). Round to nearest is monotone: no
;      relative error model is needed.
(set-logic ALL)
(push)
(declare-const x Real) (declare-const lob Real) (declare-const hib Real)
(declare-const lof Real) (declare-const hif Real)
(assert (and (<= lob x) (<= x hib)))        ; A-BOUNDS
(assert (and (<= lof lob) (<= hib hif)))    ; the test passed
(assert (not (and (<= lof x) (<= x hif))))
(check-sat)
(pop)
;  (2a) the low side
(push)
(declare-const lb (_ FloatingPoint 11 53))
(declare-const mu (_ FloatingPoint 11 53))
(assert (and (not (fp.isNaN lb)) (not (fp.isInfinite lb))))
(assert (and (not (fp.isNaN mu)) (not (fp.isInfinite mu)) (not (fp.isNegative mu))))
(assert (fp.gt (fp.sub RNE lb mu) lb))
(check-sat)
(pop)
;  (2b) the high side
(push)
(declare-const hb (_ FloatingPoint 11 53))
(declare-const mu (_ FloatingPoint 11 53))
(assert (and (not (fp.isNaN hb)) (not (fp.isInfinite hb))))
(assert (and (not (fp.isNaN mu)) (not (fp.isInfinite mu)) (not (fp.isNegative mu))))
(assert (fp.lt (fp.add RNE hb mu) hb))
(check-sat)
(pop)
