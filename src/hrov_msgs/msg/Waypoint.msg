# A go-to task. NaN depth keeps the current depth reference.
Header header
string name
float64 north                # m
float64 east                 # m
float64 depth                # m or NaN
float64 speed                # m/s
float64 radius               # arrival radius, m
