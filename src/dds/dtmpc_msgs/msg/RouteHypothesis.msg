# One route an object may follow, with its probability (part of Object).
string route          # id of a route the node knows (scenario or /dtmpc/routes); else rejected
float64 probability   # P(the object follows this route), in [0, 1]
float64 s_on_route_m  # the object's position projected on this route [m]
