Header header                # frame_id: base_link_frd
float64 depth                # m, positive down
