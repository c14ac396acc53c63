-- A kick configuration written for kick-designer's tests in the structure of the UPennalizers
-- DARwIn-OP kick configuration (module, vector, math.pi, nested kick.def tables); its figures are
-- the authors' 2012 ones as ../shared/upenn/authors_2012.toml lists them.
module(..., package.seeall);
require('vector')

kick = {};

local deg = math.pi / 180
gyroFactor = 0.273 * math.pi / 300 / 1024;

kick.ankleImuParamX = {0.6, 0.2 * gyroFactor, 0, 15 * deg};
kick.qLArm = deg * vector.new({95, 22, -135});
kick.qRArm = vector.new({95, -22, -135}) * deg;
kick.armGain = 0.10;
kick.bodyHeight = 0.295;
kick.hipRollCompensation = 5 * math.pi / 180;

kick.def = {};

-- supportLeg 1: standing on the right foot, the left one kicks
kick.def["kickForwardLeft"] = {
  supportLeg = 1,
  def = {
    {1, 0.6, {-0.01, -0.050, 0}, 0.303},
    {2, 0.3, {-0.01, -0.055, 0}, {-0.06, -0.02, 0}, 0.05, 0},
    {2, 0.1, {-0.03, -0.055, 0}, {-0.06, 0, 0}, 0.10, 40 * math.pi / 180},
    {4, 0.2, {-0.03, -0.055, 0}, {0.30, 0, 0}, 0.07, 0 * math.pi / 180},
    {2, 0.6, {-0.01, -0.055, 0}, {-0.18, 0.010, 0}, 0, 0},
    {1, 0.6, {-0.00, -0.02, 0}},
    {6, 0.6, {0.000, -0.01, 0}},
  },
};

kick.def["kickForwardRight"] = {
  supportLeg = 0,
  def = {
    {1, 0.6, {-0.01, 0.05, 0}, 0.303},
    {3, 0.3, {-0.01, 0.055, 0}, {-0.06, 0.02, 0}, 0.05, 0},
    {3, 0.1, {-0.03, 0.055, 0}, {-0.06, 0.0, 0}, 0.10, 40 * deg},
    {5, 0.2, {-0.03, 0.055, 0}, {0.30, 0, 0}, 0.07, 0 * deg},
    {3, 0.6, {-0.01, 0.055, 0}, {-0.18, -0.010, 0}, 0, 0},
    {1, 0.6, {-0.00, 0.02, 0}},
    {6, 0.6, {0.000, 0.01, 0}},
  },
}

-- foot yaws in bare radians, as the side kicks write them
kick.def["kickSideLeft"] = {
  supportLeg = 1,
  def = {
    {1, 0.6, {-0.01, -0.05, 0}, 0.299},
    {2, 0.4, {-0.01, -0.05, 0}, {0, 0.04, 0.6}, 0.03, 0 * deg},
    {4, 0.2, {-0.01, -0.05, 0}, {0.06, -0.16, -0.9}, 0.03, 0 * deg},
    {2, 0.4, {-0.01, -0.05, 0}, {-0.15, 0.017, 0.3}, 0, 0},
    {6, 0.6, {0.00, 0.00, 0}},
  },
}

kick.def["kickSideRight"] = {
  supportLeg = 0,
  def = {
    {1, 0.6, {-0.01, 0.05, 0}, 0.299},
    {3, 0.4, {-0.01, 0.05, 0}, {0, -0.04, -0.6}, 0.03, 0 * deg},
    {5, 0.2, {-0.01, 0.05, 0}, {0.06, 0.16, 0.9}, 0.03, 0 * deg},
    {3, 0.4, {-0.01, 0.05, 0}, {-0.15, -0.017, -0.3}, 0, 0},
    {6, 0.6, {0.00, 0.00, 0}},
  },
}

-- a table outside kick.def (the importer reads kick.def only)
kick.kickSlow = {
  {1, 0.6, {-0.010, -0.055, 0}, 0.299},
}
