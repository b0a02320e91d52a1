# Generalised force in {B} (FRD): X Y Z (N), K M N (N m).
Header header
float64[6] tau
