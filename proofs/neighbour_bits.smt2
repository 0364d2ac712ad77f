; Proof obligation X3-NBR (proofs/octree-completeness.md, Theorem: "X is the
; equal-size neighbour at some direction d, or a leaf larger than it
; (returned by Neighbour)"): integer neighbour finding, Samet's method in the
; form `Octree::Neighbour` uses (src/core/index/octree.cpp), over the 32-bit
; coordinates the code uses, for every depth k <= 24 the index allows.
; The node at depth k has coordinates i_a in [0, 2^k); its neighbour at
; d (d_a in {-1, 0, 1}) has j_a = i_a + d_a, and the code returns kNull unless
; 0 <= j_a < 2^k. It climbs up = bit_width((ix^jx) | (iy^jy) | (iz^jz))
; parents, then descends taking child ((jx >> l) & 1) | ((jy >> l) & 1) << 1 |
; ((jz >> l) & 1) << 2 at level l = up-1 .. 0, stopping at a leaf.
; Assumption A-TILE (Validate's invariant 4, test: unit:Validate sees each
; corruption a bug could leave ...): a child c of a node with coordinates n
; has coordinates 2 n_a + bit_a(c), its parent's are its own >> 1.
; Assumption A-NBR (test: unit:neighbour finding: all 26 directions,
; neighbours of different sizes): the code is this algorithm.
; Queries, each expected unsat:
;  (1) up <= k: the climb never passes the root;
;  (2) after climbing `up` parents (coordinates i_a >> up) the node is j's
;      ancestor at that depth: i_a >> up = j_a >> up for every axis;
;  (3) it is the nearest common ancestor: for d != 0, up >= 1 and one level
;      lower the two paths differ on some axis;
;  (4) each descent step keeps the invariant "the node's coordinates are
;      j >> (l + 1)": the child taken has 2 (j >> (l+1)) + ((j >> l) & 1) = j >> l,
;      so descending to level 0 reaches j (the equal-size neighbour), and
;      stopping at a leaf at level l returns the leaf containing j's cell.
(set-logic QF_BV)
(declare-const k (_ BitVec 32))
(declare-const ix (_ BitVec 32)) (declare-const iy (_ BitVec 32)) (declare-const iz (_ BitVec 32))
(declare-const dx (_ BitVec 32)) (declare-const dy (_ BitVec 32)) (declare-const dz (_ BitVec 32))
(declare-const up (_ BitVec 32))
(define-fun one () (_ BitVec 32) #x00000001)
(define-fun size () (_ BitVec 32) (bvshl one k))
(define-fun unit ((d (_ BitVec 32))) Bool (or (= d #x00000000) (= d #x00000001) (= d #xffffffff)))
(define-fun jx () (_ BitVec 32) (bvadd ix dx))
(define-fun jy () (_ BitVec 32) (bvadd iy dy))
(define-fun jz () (_ BitVec 32) (bvadd iz dz))
(define-fun diff () (_ BitVec 32) (bvor (bvxor ix jx) (bvxor iy jy) (bvxor iz jz)))
; up = bit_width(diff): diff >> up = 0, and up = 0 or bit up-1 of diff is set
(define-fun bitwidth () Bool (and (bvule up #x00000020) (= (bvlshr diff up) #x00000000)
                                  (or (= up #x00000000) (not (= (bvlshr diff (bvsub up one)) #x00000000)))))
(define-fun pre () Bool
  (and (bvule k #x00000018) (bvult ix size) (bvult iy size) (bvult iz size) (unit dx) (unit dy) (unit dz)
       ; the code's range check, in 64-bit signed arithmetic: 0 <= j < 2^k (j = -1 wraps to 2^32 - 1 here)
       (bvult jx size) (bvult jy size) (bvult jz size) bitwidth))
(push)
(assert pre)
(assert (not (bvule up k)))
(check-sat)
(pop)
(push)
(assert pre)
(assert (not (and (= (bvlshr ix up) (bvlshr jx up)) (= (bvlshr iy up) (bvlshr jy up)) (= (bvlshr iz up) (bvlshr jz up)))))
(check-sat)
(pop)
(push)
(assert pre)
(assert (not (and (= dx #x00000000) (= dy #x00000000) (= dz #x00000000))))
(define-fun upm () (_ BitVec 32) (bvsub up one))
(assert (not (and (bvuge up one)
                  (or (not (= (bvlshr ix upm) (bvlshr jx upm))) (not (= (bvlshr iy upm) (bvlshr jy upm)))
                      (not (= (bvlshr iz upm) (bvlshr jz upm)))))))
(check-sat)
(pop)
(push)
(declare-const j (_ BitVec 32)) (declare-const l (_ BitVec 32))
(assert (bvult l #x00000018))
(assert (not (= (bvadd (bvshl (bvlshr j (bvadd l one)) one) (bvand (bvlshr j l) one)) (bvlshr j l))))
(check-sat)
(pop)
