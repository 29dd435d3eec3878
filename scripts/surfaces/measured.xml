<scene version="3.0.0">
  <!-- measured: RGL-format files written by scenes_vs_mitsuba.py (write_measured): isotropic, anisotropic over the full circle of azimuths, and anisotropic over half of it (reduction 2). -->
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,1,3.8" target="0,0.6,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="48"/><integer name="height" value="32"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8,0.8,0.75"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="1.6"/><rotate x="1" angle="-90"/></transform><ref id="white"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="90"/><translate y="2"/><translate x="0.5"/></transform>
    <emitter type="area"><rgb name="radiance" value="12"/></emitter>
  </shape>
  <emitter type="constant"><rgb name="radiance" value="0.3,0.35,0.45"/></emitter>
  <shape type="sphere"><point name="center" x="-0.8" y="0.4" z="0.1"/><float name="radius" value="0.4"/>
    <bsdf type="measured"><string name="filename" value="measured_iso.bsdf"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.05" y="0.4" z="0.2"/><float name="radius" value="0.38"/>
    <bsdf type="measured"><string name="filename" value="measured_aniso.bsdf"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="0.85" y="0.4" z="0.0"/><float name="radius" value="0.38"/>
    <bsdf type="measured"><string name="filename" value="measured_half.bsdf"/></bsdf></shape>
</scene>
