<!DOCTYPE CurveSetXML>
<curve_set image_width="64" image_height="48" nb_curves="2" >
 <curve nb_control_points="4" nb_left_colors="2" nb_right_colors="1" nb_blur_points="1" lifetime="1" >
  <control_points_set>
   <control_point x="10" y="5" />
   <control_point x="20" y="30" />
   <control_point x="30" y="10" />
   <control_point x="40" y="60" />
  </control_points_set>
  <left_colors_set>
   <left_color G="59" R="46" globalID="0" B="181" />
   <left_color G="110" R="81" globalID="2" B="201" />
  </left_colors_set>
  <right_colors_set>
   <right_color G="200" R="10" globalID="0" B="20" />
  </right_colors_set>
  <blur_points_set>
   <best_scale value="0" globalID="0" />
  </blur_points_set>
 </curve>
 <curve nb_control_points="7" nb_left_colors="1" nb_right_colors="1" nb_blur_points="1" lifetime="1" >
  <control_points_set>
   <control_point x="5" y="5" />
   <control_point x="5" y="20" />
   <control_point x="15" y="20" />
   <control_point x="15" y="5" />
   <control_point x="25" y="5" />
   <control_point x="25" y="5" />
   <control_point x="40" y="40" />
  </control_points_set>
  <left_colors_set>
   <left_color G="0" R="255" globalID="0" B="0" />
  </left_colors_set>
  <right_colors_set>
   <right_color G="255" R="255" globalID="4" B="255" />
  </right_colors_set>
  <blur_points_set>
   <best_scale value="0" globalID="0" />
  </blur_points_set>
 </curve>
</curve_set>
