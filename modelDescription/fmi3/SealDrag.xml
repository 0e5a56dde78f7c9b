<?xml version="1.0" encoding="UTF-8"?>
<!-- What only SealDrag's FMI 3.0 description declares. ../SealDrag.xml stays the one
     declaration of its scalar variables (FMI 2.0 and 3.0); build/fmi3.rs adds this file to the
     FMI 3.0 description it writes from there:
     - the capability flag mightReturnEarlyFromDoStep (the model's stick/slip event,
       src/models/seal_drag.rs);
     - grid_ny, the FMI 2.0 Integer parameter, as a UInt64 structural parameter (set in
       Configuration Mode) that the arrays' Dimension references;
     - the contact fields across the seal width as Float64 array outputs, one value per axial
       grid cell from the air side (y = 0) to the fluid side, each the circumferential mean of
       its row (src/seal/fields.rs, the profiles `sealdrag solve` writes with its fields option). -->
<Fmi3Extension mightReturnEarlyFromDoStep="true">
  <StructuralParameter name="grid_ny"/>
  <Array name="film_pressure" valueReference="900" unit="Pa" displayUnit="MPa" dimension="grid_ny" description="Film (fluid) pressure across the seal width at the piston's current position: one value per axial grid cell centre from the air side to the fluid side, each the circumferential mean of its row; the film of the last solve (0 before the first step and right after an FMU state is restored)"/>
  <Array name="asperity_pressure" valueReference="901" unit="Pa" displayUnit="MPa" dimension="grid_ny" description="Asperity contact pressure across the seal width, per axial grid cell from the air side to the fluid side (circumferential mean of each row), as film_pressure"/>
  <Array name="film_thickness" valueReference="902" unit="m" displayUnit="um" dimension="grid_ny" description="Film thickness (expected gap) across the seal width, per axial grid cell from the air side to the fluid side (circumferential mean of each row), as film_pressure"/>
</Fmi3Extension>
