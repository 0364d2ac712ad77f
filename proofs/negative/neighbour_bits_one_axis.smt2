; Negative control of neighbour_bits (2): the nearest common ancestor taken
; from the x coordinates alone (diff = ix ^ jx) is not an ancestor of j when
; the move is along y or z. Expected sat.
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
(define-fun diff () (_ BitVec 32) (bvxor ix jx))  ; the planted error: the x axis alone
; up = bit_width(diff): diff >> up = 0, and up = 0 or bit up-1 of diff is set
(define-fun bitwidth () Bool (and (bvule up #x00000020) (= (bvlshr diff up) #x00000000)
                                  (or (= up #x00000000) (not (= (bvlshr diff (bvsub up one)) #x00000000)))))
(define-fun pre () Bool
  (and (bvule k #x00000018) (bvult ix size) (bvult iy size) (bvult iz size) (unit dx) (unit dy) (unit dz)
       ; the code's range check, in 64-bit signed arithmetic: 0 <= j < 2^k (j = -1 wraps to 2^32 - 1 here)
       (bvult jx size) (bvult jy size) (bvult jz size) bitwidth))
(push)
(assert pre)
(assert (not (and (= (bvlshr ix up) (bvlshr jx up)) (= (bvlshr iy up) (bvlshr jy up)) (= (bvlshr iz up) (bvlshr jz up)))))
(check-sat)
(pop)
