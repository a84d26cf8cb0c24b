# Exact stopping time and distance of a sphere launched at v0 with no spin on a plane
# (sliding friction mu, rolling resistance mu_r = tan psi, CDT torque mu_r r m g):
# sliding phase until v = omega r, then rolling with deceleration g mu_r / 1.4.
function exact(psi_deg, phi_deg, v0, g,    mu, mur, t1, v1, s1, ar) {
  mu = sin(phi_deg*PI/180)/cos(phi_deg*PI/180); mur = sin(psi_deg*PI/180)/cos(psi_deg*PI/180)
  t1 = v0/(g*(mu + 2.5*(mu - mur))); v1 = v0 - mu*g*t1; s1 = v0*t1 - 0.5*mu*g*t1*t1
  ar = g*mur/1.4
  EX_T = t1 + v1/ar; EX_S = s1 + v1*v1/(2*ar); EX_T1 = t1; EX_V1 = v1
}
BEGIN { PI = atan2(0, -1) }
