; Proof obligation X3-L1 (proofs/octree-completeness.md, Lemma 1): every point
; of the new shape S' is within delta = max_v |v' - v| + |r' - r| of a point of
; the old shape S.
; Code: `Displacement` (src/core/geometry/distance.cpp).
; Assumption A-DISP (test: unit:A-DISP Displacement is the largest core-vertex
; displacement plus the radius change, and bounds every point): Displacement
; returns max over the core vertices of |v' - v| plus |r' - r|.
; Queries, each expected unsat:
;  (1) convexity along a segment (1a-1c): the displacement d(t) = (1-t) d0 + t d1 of an
;      affine map is at most the larger end value, t in [0, 1]. A box's
;      parameter cube [-1, 1]^3 is reached from its 8 vertices by such
;      segments (first along u_x between vertex pairs, then u_y between those
;      edge points, then u_z), so the maximum over the box is at a vertex;
;  (2) the partner y = x + min(r, r') w of y' = x' + r' w (|w| <= 1) lies in S
;      (its offset from the core is at most r) and the radius term
;      r' - min(r, r') is at most |r' - r|;
;  (3) triangle step (3a-3c): with |x' - x| <= D, |y' - y| = |(x' - x) + s w|
;      <= D + s for s = r' - min(r, r') >= 0 and |w| <= 1 (Cauchy-Schwarz in
;      the form (a.w)^2 <= |a|^2 |w|^2, via Lagrange's identity).
; Together: |y' - y| <= max_v |v' - v| + |r' - r| = delta.
(set-logic QF_NRA)
(declare-const t Real)
(declare-const a1 Real) (declare-const a2 Real) (declare-const a3 Real)
(declare-const b1 Real) (declare-const b2 Real) (declare-const b3 Real)
(define-fun d1 () Real (+ (* (- 1 t) a1) (* t b1)))
(define-fun d2 () Real (+ (* (- 1 t) a2) (* t b2)))
(define-fun d3 () Real (+ (* (- 1 t) a3) (* t b3)))
(define-fun Na () Real (+ (* a1 a1) (* a2 a2) (* a3 a3)))
(define-fun Nb () Real (+ (* b1 b1) (* b2 b2) (* b3 b3)))
(define-fun ab () Real (+ (* a1 b1) (* a2 b2) (* a3 b3)))
(define-fun Nt () Real (+ (* d1 d1) (* d2 d2) (* d3 d3)))
; (1a) |d(t)|^2 = (1-t)^2 |a|^2 + 2 t (1-t) a.b + t^2 |b|^2 (an identity)
(push)
(assert (not (= Nt (+ (* (- 1 t) (- 1 t) Na) (* 2 t (- 1 t) ab) (* t t Nb)))))
(check-sat)
(pop)
; (1b) 2 a.b <= |a|^2 + |b|^2 (from |a - b|^2 >= 0)
(push)
(assert (not (<= (* 2 ab) (+ Na Nb))))
(check-sat)
(pop)
; (1c) hence |d(t)|^2 <= (1-t) |a|^2 + t |b|^2 <= max(|a|^2, |b|^2), in the
; abstract quantities of (1a) and (1b)
(push)
(declare-const na Real) (declare-const nb Real) (declare-const p Real)
(assert (and (>= t 0) (<= t 1) (>= na 0) (>= nb 0) (<= (* 2 p) (+ na nb))))
(define-fun nt () Real (+ (* (- 1 t) (- 1 t) na) (* 2 t (- 1 t) p) (* t t nb)))
(assert (> nt na))
(assert (> nt nb))
(check-sat)
(pop)
(declare-const r Real) (declare-const rp Real)
(declare-const w1 Real) (declare-const w2 Real) (declare-const w3 Real)
(push)
(define-fun m () Real (ite (<= r rp) r rp))
(define-fun absdr () Real (ite (>= rp r) (- rp r) (- r rp)))
(assert (and (>= r 0) (>= rp 0)))
(assert (<= (+ (* w1 w1) (* w2 w2) (* w3 w3)) 1))
; negated: the partner's offset |m w| exceeds r, or the radius term exceeds |r' - r|
(assert (or (> (* (* m m) (+ (* w1 w1) (* w2 w2) (* w3 w3))) (* r r))
            (> (- rp m) absdr)))
(check-sat)
(pop)
(declare-const D Real) (declare-const s Real)
(define-fun Nw () Real (+ (* w1 w1) (* w2 w2) (* w3 w3)))
(define-fun aw () Real (+ (* a1 w1) (* a2 w2) (* a3 w3)))
; (3a) |a + s w|^2 = |a|^2 + 2 s a.w + s^2 |w|^2 (an identity), a = x' - x
(push)
(define-fun e1 () Real (+ a1 (* s w1)))
(define-fun e2 () Real (+ a2 (* s w2)))
(define-fun e3 () Real (+ a3 (* s w3)))
(assert (not (= (+ (* e1 e1) (* e2 e2) (* e3 e3)) (+ Na (* 2 s aw) (* s s Nw)))))
(check-sat)
(pop)
; (3b) with |a|^2 <= D^2, |w|^2 <= 1, s >= 0 and (a.w)^2 <= |a|^2 |w|^2
; (Cauchy-Schwarz, (3c)): |a|^2 + 2 s a.w + s^2 |w|^2 <= (D + s)^2
(push)
(declare-const na Real) (declare-const nw Real) (declare-const p Real)
(assert (and (>= D 0) (>= s 0) (>= na 0) (>= nw 0) (<= nw 1) (<= na (* D D)) (<= (* p p) (* na nw))))
(assert (> (+ na (* 2 s p) (* s s nw)) (* (+ D s) (+ D s))))
(check-sat)
(pop)
; (3c) Cauchy-Schwarz by Lagrange's identity: |a|^2 |w|^2 - (a.w)^2 is a sum of squares
(push)
(define-fun c12 () Real (- (* a1 w2) (* a2 w1)))
(define-fun c13 () Real (- (* a1 w3) (* a3 w1)))
(define-fun c23 () Real (- (* a2 w3) (* a3 w2)))
(assert (not (= (- (* Na Nw) (* aw aw)) (+ (* c12 c12) (* c13 c13) (* c23 c23)))))
(check-sat)
(pop)
