<!-- Disks: a floor, two standing disks and a disk light above them, seen partly through a
     pane of thin glass (`thindielectric`), with the default (gaussian) reconstruction
     filter. Its BSDFs come from an <include>d file. $sampler chooses the sampler
     (multijitter by default) and $integrator the integrator (`path` by default, or
     `direct`). Rendered alike by Mitsuba 3 and musa (python/tests/test_against_mitsuba.py);
     $spp, $width, $height, $sampler and $integrator may be set with -D. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <default name="sampler" value="multijitter"/>
    <default name="integrator" value="path"/>
    <include filename="include/paints.xml"/>
    <integrator type="$integrator"/>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0.3, 1.2, 3" target="0, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="$sampler">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
        </film>
    </sensor>
    <emitter type="constant">
        <rgb name="radiance" value="0.15, 0.17, 0.2"/>
    </emitter>
    <shape type="disk">
        <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate x="0.3" y="2" z="0.3"/></transform>
        <emitter type="area"><rgb name="radiance" value="6, 5.5, 5"/></emitter>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="2.5"/><rotate x="1" angle="-90"/></transform>
        <ref id="paper"/>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.4"/><rotate y="1" angle="25"/><translate x="-0.6" y="0.4" z="-0.4"/></transform>
        <ref id="teal"/>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="-35"/><translate x="0.55" y="0.3" z="-0.2"/></transform>
        <ref id="copper"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.35" y="0.3"/><rotate y="1" angle="20"/><translate x="-0.45" y="0.45" z="0.3"/></transform>
        <bsdf type="thindielectric"/>
    </shape>
</scene>
