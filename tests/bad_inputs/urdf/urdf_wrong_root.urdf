<?xml version="1.0"?>
<robo name="x"><link name="base_link"/></robo>
