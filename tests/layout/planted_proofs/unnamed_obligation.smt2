; planted: not named in the map
(check-sat)
